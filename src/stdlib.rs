//! The standard library modules, embedded in the binary so an installed `drivec` works from
//! any directory. Their sources are in `stdlib/`.

/// (module name, source text)
pub const MODULES: &[(&str, &str)] = &[
    ("materials", include_str!("../stdlib/materials.drive")),
    ("motors", include_str!("../stdlib/motors.drive")),
];

pub fn module(name: &str) -> Option<&'static str> {
    MODULES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}
