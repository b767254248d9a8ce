//! The elaborated model: plain data in SI units, every reference resolved to an index,
//! every parameter carrying its exact first derivatives with respect to the design variables.
//! This is the contract between the front end (`elab`) and everything after it.
//!
//! Frames: each node has a local frame whose x axis is the axis of rotation (the shaft axis),
//! y and z lateral. Per-axis data use [`Axis`] order: axial x, lateral y, lateral z, torsion
//! (about x), tilt about y, tilt about z.

pub mod blocks;

use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct DesignId(pub usize);
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct NodeId(pub usize);
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct GearId(pub usize);
/// Index into `Model::springs` (springs and bearings).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct SpringId(pub usize);
/// Index into `Model::shafts`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct ShaftId(pub usize);
/// Index into `Model::meshes`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct MeshId(pub usize);
/// Index into `Model::motors`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct MotorId(pub usize);
/// Index into `Model::rigids`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct RigidId(pub usize);
/// Index into `Model::planetaries`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct PlanetaryId(pub usize);
/// Index into `Model::analyses`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct AnalysisId(pub usize);

impl RigidId {
    /// The rigid element of a node declared `rigid` whose body is not read yet. A body that
    /// fails to read leaves it, and the model with errors is never returned.
    pub const UNREAD: RigidId = RigidId(usize::MAX);
}

/// A parameter value in SI units with its exact derivatives d value / d design variable,
/// sorted by design variable; absent entries are zero.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Param {
    pub value: f64,
    pub grad: Vec<(DesignId, f64)>,
}

impl Param {
    pub fn constant(value: f64) -> Param {
        Param {
            value,
            grad: Vec::new(),
        }
    }

    /// d value / d design `id`.
    pub fn derivative(&self, id: DesignId) -> f64 {
        self.grad
            .iter()
            .find(|(d, _)| *d == id)
            .map_or(0.0, |(_, g)| *g)
    }
}

pub type Vec3 = [Param; 3];

/// Which generalized coordinates each node carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DofSet {
    /// Torsion only: one coordinate per node.
    Torsional,
    /// Lateral-torsional: lateral y, lateral z and torsion per node.
    Planar,
    /// All six coordinates per node.
    Spatial,
}

impl DofSet {
    pub const ALL: [DofSet; 3] = [DofSet::Torsional, DofSet::Planar, DofSet::Spatial];

    pub fn name(self) -> &'static str {
        match self {
            DofSet::Torsional => "torsional",
            DofSet::Planar => "planar",
            DofSet::Spatial => "spatial",
        }
    }

    /// The axes a node has in this DOF set.
    pub fn axes(self) -> &'static [Axis] {
        match self {
            DofSet::Torsional => &[Axis::Torsion],
            DofSet::Planar => &[Axis::LateralY, Axis::LateralZ, Axis::Torsion],
            DofSet::Spatial => &Axis::ALL,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    Axial,
    LateralY,
    LateralZ,
    Torsion,
    TiltY,
    TiltZ,
}

impl Axis {
    pub const ALL: [Axis; 6] = [
        Axis::Axial,
        Axis::LateralY,
        Axis::LateralZ,
        Axis::Torsion,
        Axis::TiltY,
        Axis::TiltZ,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn is_rotation(self) -> bool {
        matches!(self, Axis::Torsion | Axis::TiltY | Axis::TiltZ)
    }

    pub fn name(self) -> &'static str {
        match self {
            Axis::Axial => "x",
            Axis::LateralY => "y",
            Axis::LateralZ => "z",
            Axis::Torsion => "torsion",
            Axis::TiltY => "tilt_y",
            Axis::TiltZ => "tilt_z",
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DesignVar {
    pub name: String,
    pub doc: Option<String>,
    /// SI unit of the variable, as text (`N*m/rad`).
    pub unit: String,
    pub nominal: f64,
    pub lower: f64,
    pub upper: f64,
    /// Every model parameter that depends on this variable.
    pub bindings: Vec<Binding>,
}

/// A parameter bound to a design variable: `safety.torsion` with d parameter / d variable.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Binding {
    pub parameter: String,
    pub derivative: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Model {
    pub name: String,
    pub doc: Option<String>,
    /// The DOF set analyses use unless they choose another.
    pub dofs: DofSet,
    pub designs: Vec<DesignVar>,
    pub nodes: Vec<Node>,
    pub rigids: Vec<Rigid>,
    pub springs: Vec<Spring>,
    pub shafts: Vec<Shaft>,
    pub gears: Vec<Gear>,
    pub meshes: Vec<Mesh>,
    pub planetaries: Vec<Planetary>,
    pub motors: Vec<Motor>,
    pub loads: Vec<Load>,
    pub damping: Option<Rayleigh>,
    pub analyses: Vec<Analysis>,
}

impl Model {
    pub fn node_by_name(&self, name: &str) -> Option<NodeId> {
        self.nodes.iter().position(|n| n.name == name).map(NodeId)
    }

    /// Elements of every kind, as a summary counts them.
    pub fn element_count(&self) -> usize {
        self.rigids.len()
            + self.springs.len()
            + self.shafts.len()
            + self.gears.len()
            + self.meshes.len()
            + self.planetaries.len()
            + self.motors.len()
            + self.loads.len()
    }

    pub fn design_by_name(&self, name: &str) -> Option<DesignId> {
        self.designs
            .iter()
            .position(|d| d.name == name)
            .map(DesignId)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Node {
    /// Declared nodes keep their name; generated ones are `shaft[2]` or `planetary.planet[1]`.
    pub name: String,
    pub origin: NodeOrigin,
    /// Position of the node in the global frame, if given.
    pub position: Option<Vec3>,
    /// The sense in which the node turns when the motor drives the train forward, where the
    /// gear train determines it (external meshes reverse it); `Open` where it does not.
    pub direction: Sense,
    /// The node's speed per unit speed of the first motor whose rotor moves with it in every
    /// motion of the drive (negative: turning against it); `None` where no motor fixes it.
    pub spin: Option<f64>,
}

/// Which way a part turns when the motors drive the train forward.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Sense {
    Positive,
    Negative,
    /// Nothing fixes it (no motor reaches the part), or nothing needs it (a fan load opposes
    /// the actual rotation, whichever it is).
    Open,
}

impl Sense {
    /// +1, -1, or 0 for `Open`.
    pub fn sign(self) -> f64 {
        match self {
            Sense::Positive => 1.0,
            Sense::Negative => -1.0,
            Sense::Open => 0.0,
        }
    }

    pub fn is_open(self) -> bool {
        self == Sense::Open
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeOrigin {
    /// `node n { ... }`: a massless joint.
    Declared,
    /// `rigid n { ... }`: the node of rigid element `rigids[i]`.
    Rigid(RigidId),
    /// The `index`-th interior node (1-based) of shaft `shafts[i]`.
    ShaftInterior { shaft: ShaftId, index: usize },
    /// Planet `index` (1-based) of planetary set `planetaries[i]`.
    Planet { set: PlanetaryId, index: usize },
}

/// A rigid finite element (5.1): `M = diag(m, m, m, Ix, Iy, Iz)` in its principal axes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Rigid {
    pub name: String,
    pub node: NodeId,
    pub mass: Option<Param>,
    /// Polar moment of inertia about the node's x (rotation) axis.
    pub inertia: Param,
    pub inertia_y: Option<Param>,
    pub inertia_z: Option<Param>,
    /// Rotations about x, y, z (applied in that order) from the node frame to the principal axes.
    pub orientation: Option<Vec3>,
}

/// A massless spring-damper element (5.2) between two nodes, or from a node to ground.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spring {
    pub name: String,
    /// True for `bearing` declarations (a spring to ground with radial/axial stiffness).
    pub bearing: bool,
    pub a: NodeId,
    /// `None`: the element is fastened to the ground.
    pub b: Option<NodeId>,
    /// Stiffness per [`Axis`] in the element's principal axes; `None` is no stiffness.
    pub stiffness: [Option<Param>; 6],
    pub damping: [Option<Param>; 6],
    /// Attachment points relative to the nodes, in the node frames.
    pub offset_a: Option<Vec3>,
    pub offset_b: Option<Vec3>,
    pub orientation: Option<Vec3>,
}

/// A shaft discretized into beam finite elements between two nodes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Shaft {
    pub name: String,
    pub a: NodeId,
    pub b: NodeId,
    /// a, the interior nodes, b: `elements + 1` nodes.
    pub nodes: Vec<NodeId>,
    pub elements: usize,
    pub length: Param,
    pub outer_diameter: Param,
    pub inner_diameter: Param,
    pub material: Material,
    /// The beam theory of its bending (axial and torsion are the same in both).
    pub beam: BeamTheory,
}

/// How a shaft element bends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum BeamTheory {
    /// Plane sections stay normal to the axis: no shear deformation, no rotary inertia.
    EulerBernoulli,
    /// Shear deformation (Cowper's shear coefficient) and the section's rotary inertia.
    Timoshenko,
}

impl BeamTheory {
    /// A shaft without a `beam` key is Timoshenko below this slenderness `L / r_g` (length over
    /// the section's radius of gyration `sqrt(I / A)`): there Euler-Bernoulli's first free-free
    /// bending frequency of a steel shaft errs by more than 1 % for some circular section, solid
    /// to thin-walled (the crossings lie at 65 to 74; `tests/timoshenko.rs` measures them).
    pub const SQUAT: f64 = 75.0;

    /// The word of the `beam` key.
    pub fn word(self) -> &'static str {
        match self {
            BeamTheory::EulerBernoulli => "euler_bernoulli",
            BeamTheory::Timoshenko => "timoshenko",
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Material {
    pub name: String,
    /// Young's modulus, shear modulus, density.
    pub e: Param,
    pub g: Param,
    pub rho: Param,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Gear {
    pub name: String,
    pub node: NodeId,
    pub teeth: Option<u32>,
    /// Normal module.
    pub module: Option<Param>,
    /// Pitch radius (transverse).
    pub radius: Param,
    pub pressure_angle: Option<Param>,
    pub helix: Option<Param>,
    pub width: Option<Param>,
    /// Axial distance from the node to the mesh pole (u_o in (5.4)).
    pub offset: Option<Param>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MeshKind {
    External,
    Internal,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Turning {
    /// alpha = alpha_n
    Left,
    /// alpha = pi - alpha_n
    Right,
}

/// A gear mesh (5.3)-(5.8).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Mesh {
    pub name: String,
    pub a: GearId,
    pub b: GearId,
    /// Zero for a rigid mesh.
    pub stiffness: Param,
    pub damping: Option<Param>,
    /// `stiffness = rigid`: no deflection along the line of action, a constraint `w . q = 0`
    /// that assembly eliminates instead of a stiffness.
    pub rigid: bool,
    pub kind: MeshKind,
    pub turning: Turning,
    /// Nominal (normal) pressure angle and helix angle of the pair.
    pub pressure_angle: Param,
    pub helix: Param,
    /// The configuration angle gamma of the line of centres, when given explicitly;
    /// otherwise it follows from the node positions.
    pub angle: Option<Param>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Ring {
    /// Rigid and fixed, as in the paper.
    Fixed,
    /// Turning with a node.
    OnNode(NodeId),
}

/// A planetary set (5.9)-(5.13).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Planetary {
    pub name: String,
    pub sun: NodeId,
    pub carrier: NodeId,
    pub ring: Ring,
    pub sun_teeth: Option<u32>,
    pub ring_teeth: Option<u32>,
    pub planet_teeth: Option<u32>,
    pub sun_radius: Param,
    pub ring_radius: Param,
    pub planet_radius: Param,
    pub pressure_angle: Param,
    pub helix: Param,
    pub sun_mesh_stiffness: Param,
    pub ring_mesh_stiffness: Param,
    pub mesh_damping: Option<Param>,
    pub planet_bearing_stiffness: Param,
    pub planet_bearing_damping: Option<Param>,
    pub planet_mass: Option<Param>,
    pub planet_inertia: Param,
    pub planet_inertia_tilt: Option<Param>,
    /// The planets: node and position angle gamma_k0 at carrier angle zero.
    pub planets: Vec<Planet>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Planet {
    pub node: NodeId,
    pub angle: Param,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cage {
    Single,
    Double,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Connection {
    Star,
    Delta,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Frame {
    Synchronous,
    Stationary,
}

/// An induction motor (4.1)-(4.6). Circuit values are per winding as written in the source
/// (data-sheet and Modelica convention); `connection` says how they map onto the
/// power-invariant two-axis model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Motor {
    pub name: String,
    pub cage: Cage,
    pub pole_pairs: u32,
    pub rotor: NodeId,
    pub frame: Frame,
    pub rs: Param,
    pub ls: Param,
    pub lm: Param,
    /// Starting cage (the only cage of a single-cage motor).
    pub rr: Param,
    pub lr: Param,
    /// Operating cage and common rotor leakage of a double cage.
    pub double: Option<DoubleCage>,
    pub supply: Supply,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DoubleCage {
    pub rp: Param,
    pub lp: Param,
    pub lw: Param,
    pub rw: Param,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Supply {
    /// Line-to-line RMS voltage.
    pub voltage: Param,
    pub frequency: Param,
    pub connection: Connection,
    pub switch_on: Param,
    pub events: Vec<SupplyEvent>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SupplyEvent {
    /// From `time` on, the voltage is `factor` times its nominal value.
    VoltageStep { time: Param, factor: Param },
    /// From `time` for `duration`, the voltage is `factor` times nominal.
    VoltageDip {
        time: Param,
        duration: Param,
        factor: Param,
    },
    /// The frequency goes linearly from `from` to `to` over `duration` from `time`, the
    /// voltage in proportion (constant U/f, as a scalar converter).
    FrequencyRamp {
        time: Param,
        duration: Param,
        from: Param,
        to: Param,
    },
}

/// A load on a node. Its torques brake the drive: they act against `direction`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Load {
    pub name: String,
    pub node: NodeId,
    /// The sense the node turns when driven (from the gear train or `direction`); `Open` for
    /// a pure fan load, which opposes the actual rotation whatever it is.
    pub direction: Sense,
    pub torque: Option<Param>,
    /// `T_n (omega / omega_n)^2`, opposing the actual rotation.
    pub fan: Option<Fan>,
    /// Torque against speed, linear in between, held constant outside.
    pub table: Vec<(Param, Param)>,
    pub steps: Vec<LoadStep>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Fan {
    pub torque: Param,
    pub speed: Param,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LoadStep {
    /// From `time` on, the load factor changes by `change`: the load is multiplied by
    /// `1 + (sum of the changes of the steps passed)`, so `+30 %` then `-30 %` returns to nominal.
    Relative { time: Param, change: Param },
    /// From `time` on, `torque` is added to the braking torque.
    Absolute { time: Param, torque: Param },
}

/// Rayleigh damping (5.14): `C = alpha M + beta K`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Rayleigh {
    pub alpha: Param,
    pub beta: Param,
}

/// A named quantity a simulation can report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Output {
    /// As the user wrote it, normalized: `torque(safety)`.
    pub label: String,
    pub quantity: Quantity,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Torque in a spring (torsion axis).
    SpringTorque(SpringId),
    /// Torque in element `element` (1-based) of a shaft.
    ShaftTorque { shaft: ShaftId, element: usize },
    /// Air-gap torque M_el of a motor.
    MotorTorque(MotorId),
    /// Normal force in a mesh.
    MeshForce(MeshId),
    /// Force in a spring or bearing, along an axis or as the radial magnitude.
    SpringForce {
        spring: SpringId,
        axis: Option<Axis>,
    },
    /// Elastic deflection of a spring or bearing along an axis.
    Displacement { spring: SpringId, axis: Axis },
    /// Angular speed of a node.
    Speed(NodeId),
    /// Rotation angle of a node.
    Angle(NodeId),
    /// Current magnitude of a motor, in one circuit.
    Current { motor: MotorId, circuit: Circuit },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Circuit {
    Stator,
    /// The starting cage (the only cage of a single-cage motor).
    Rotor,
    /// The operating cage of a double cage.
    Operating,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Analysis {
    Simulate(Simulate),
    Modes(Modes),
    Sensitivity(Sensitivity),
    Optimize(Optimize),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Start {
    /// At rest with zero currents (direct-on-line start).
    Rest,
    /// From the steady operating point.
    Steady,
}

/// Ten million steps: over ten times what a minute of a drive's start-up takes at the default
/// tolerances (the peers' chain: 15k-30k steps for 2 s), and reached within minutes.
pub const DEFAULT_MAX_STEPS: usize = 10_000_000;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Simulate {
    pub name: String,
    pub dofs: DofSet,
    pub start: f64,
    pub until: f64,
    pub rtol: f64,
    pub atol: f64,
    /// Output sampling interval; `None` reports at every step.
    pub grid: Option<f64>,
    pub initial: Start,
    pub outputs: Vec<Output>,
    /// Design variables whose sensitivities are computed.
    pub vary: Vec<DesignId>,
    /// The accepted steps the run may take: a time scale far below the run's (a supply at
    /// 1 GHz) would otherwise keep it going for days, filling memory with its outputs.
    pub max_steps: usize,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Modes {
    pub name: String,
    pub dofs: DofSet,
    pub count: usize,
    /// Mode numbers (1-based) to plot.
    pub plot: Vec<usize>,
    /// Speeds of the first motor's rotor (rad/s, ascending) at which the spinning drive's
    /// modes are wanted; empty: the modes at rest.
    pub speeds: Vec<f64>,
    /// Excitation orders per revolution of the first motor's rotor, for the critical speeds.
    pub orders: Vec<f64>,
    /// `motor = coupled`: the modes of motor and mechanics linearized at the steady operating
    /// point beside the mechanical ones (`motor = none`, the default: the mechanics alone).
    pub coupled: bool,
}

/// An objective: per output (pair) one or more values of `psi = P^2` in a time window.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Objective {
    pub kind: ObjectiveKind,
    pub pairs: Vec<Output>,
    pub window: (f64, f64),
    pub normalize: Normalize,
}

/// What an objective takes of each pair's `P^2`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ObjectiveKind {
    /// The `count` largest local maxima in the window, those counted at least `separation`
    /// (s) apart.
    Peaks { count: usize, separation: f64 },
    /// The integral over the window.
    Integral,
}

/// How the pairs of one objective are made comparable (dimensionless).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Normalize {
    /// Not at all: the pairs share one unit.
    None,
    /// Each pair's `psi` divided by the square of its largest |P| in the window at the start
    /// point of the study.
    Start,
    /// Each pair's `psi` divided by the square of its reference (SI, positive), in pair order.
    References(Vec<f64>),
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sensitivity {
    pub name: String,
    /// The simulation it runs.
    pub simulation: AnalysisId,
    pub objective: Objective,
    pub vary: Vec<DesignId>,
    /// Relative parameter increase for the predicted change (0.1 = +10 %).
    pub increase: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Optimize {
    pub name: String,
    /// The simulation it runs.
    pub simulation: AnalysisId,
    pub objective: Objective,
    pub vary: Vec<DesignId>,
    pub max_iterations: usize,
    /// Initial move limit, relative to each variable's nominal.
    pub move_limit: f64,
    /// Stop when every move limit is below this (relative).
    pub tolerance: f64,
    /// `require` statements, in the order written.
    pub constraints: Vec<Constraint>,
    /// `verify = planar`: the start and the optimum simulated again in this DOF set.
    pub verify: Option<DofSet>,
}

/// A `require` statement: a measure of the drive kept within a limit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Constraint {
    /// The measure as written, normalized: `steady(current(m1))`.
    pub label: String,
    pub measure: Measurement,
    pub bound: Bound,
    /// The SI unit of the measure and its limits.
    pub unit: String,
}

/// What a constraint measures, at each design point.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measurement {
    /// The largest |P| of an output over the run.
    Peak(Output),
    /// The time at which an output first reaches `level` (from the side it starts on).
    Crossing { output: Output, level: f64 },
    /// The output at the end of the run.
    Final(Output),
    /// The output at the steady operating point.
    Steady(Output),
    /// A motor's efficiency at the steady operating point, shaft power over input power
    /// (index into `motors`).
    SteadyEfficiency { motor: MotorId },
    /// The natural frequency of mode `mode` (1-based, rigid-body modes counted, as `drivec
    /// modes` numbers them) in the simulation's DOF set, in Hz.
    Frequency { mode: usize },
    /// Every elastic natural frequency in the simulation's DOF set (an `outside` band).
    Frequencies,
}

/// The allowed values of a measure.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    AtMost(Limit),
    AtLeast(Limit),
    /// Not strictly between the two.
    Outside(Limit, Limit),
    /// From the first to the second.
    Within(Limit, Limit),
}

/// A limit in SI, or relative to the measure's value at the start point (1.1 = 110 %).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    Value(f64),
    OfStart(f64),
}
