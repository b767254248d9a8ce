//! The optimization core of `drivec optimize`: the min-max of peaks by sequential linear
//! programming (MODEL.md, section 6). [`lp`] solves each linearized problem with clarabel.

pub mod lp;
