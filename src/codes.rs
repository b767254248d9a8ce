//! Every diagnostic code, with its title and the explanation `drivec explain CODE` prints.
//! Codes by phase: E01xx syntax, E02xx names, E03xx units, E04xx model; W04xx warnings.
//! E05xx (simulation) and E06xx (optimization) are reserved for the back end.

pub struct CodeInfo {
    pub code: &'static str,
    pub title: &'static str,
    pub explanation: &'static str,
}

const fn c(code: &'static str, title: &'static str, explanation: &'static str) -> CodeInfo {
    CodeInfo {
        code,
        title,
        explanation,
    }
}

pub const CODES: &[CodeInfo] = &[
    c(
        "E0101",
        "syntax error",
        "The text does not have the shape of a .drive file.

Declarations are `kind name header { body }`:
    rigid n1 { inertia = 5 kg*m^2 }
    spring safety: n2 -- n4 { torsion = 2e5 N*m/rad }
    gear z1 on n8 { teeth = 23, module = 8 mm, pressure_angle = 20 deg }
Properties are `name = value`, separated by new lines, `,` or `;`. A value is a number with its
unit on the same line (`2.1e5 N*m/rad`), a name, a call (`sqrt(x)`), a list `[a, b]`, a tuple
`(x, y, z)`, a range `a .. b` or a timed value `x at t`. Inside a unit `*` and `/` take no
spaces: `N*m/rad`. drivec reports every syntax error of a file, each at the first token it
could not read.",
    ),
    c(
        "E0102",
        "unclosed bracket",
        "A `{`, `(` or `[` is never closed before the end of the file.

The error points at the opening bracket that is still open. Often a `}` is missing at the end
of an element a few lines above, or one is doubled inside it.",
    ),
    c(
        "E0103",
        "number out of range",
        "A number does not fit a 64-bit float: above about 1.8e308, or so small (below about 1e-308) that it would silently become zero.
Check the exponent: `2.1e5`, not `2.1e500`.",
    ),
    c(
        "E0104",
        "not UTF-8",
        "The file is not valid UTF-8 text. drivec reads .drive files as UTF-8 (units such as `µm`
and `Ω` need it); the error points at the first byte that is not. Save the file as UTF-8.",
    ),
    c(
        "E0201",
        "unknown name",
        "A name is used that no declaration introduces.

Nodes are introduced by `rigid` and `node`, gears by `gear`, values by `const` and `design`,
materials and motor types by `import` (from the stdlib) or by `material` and `motor_type`.
The message suggests the closest declared name when there is one:
    unknown node `n32`; did you mean `n31`?",
    ),
    c(
        "E0202",
        "duplicate name",
        "Two declarations share a name. Every name in a file is unique,
because results are reported by name: `torque(safety)` must mean one element.",
    ),
    c(
        "E0203",
        "wrong kind of reference",
        "A name refers to the wrong kind of thing: a mesh names a
node instead of a gear, a shaft names a gear instead of a node, a parameter names an element
instead of a constant.
    gear z1 on n8 { ... }
    mesh m: z1 -- z2 { ... }      // a mesh joins gears, not nodes",
    ),
    c(
        "E0204",
        "unknown module",
        "`import` names a module the stdlib does not have. The stdlib has
`materials` (steel, cast irons, aluminium...) and `motors` (catalogue motor types).",
    ),
    c(
        "E0205",
        "unknown import",
        "`import module.item` names an item the module does not hold; the
help line lists what it holds. Write `import materials.steel`, `import materials.{steel, cast_iron}`
or `import materials.*`.",
    ),
    c(
        "E0206",
        "unknown kind",
        "A declaration or section kind is not known where it is written.

At the top level: import, const, design, drive, material, motor_type, simulate, modes,
sensitivity, optimize. Inside `drive`: rigid, node, spring, bearing, shaft, gear, mesh,
planetary, load, motor, damping, plus const, design and `dofs = ...`. Inside a motor: `supply`;
inside a planetary set: sun, ring, planets, carrier.",
    ),
    c(
        "E0207",
        "unknown parameter",
        "A property name is not a parameter of the element. The help
line lists every parameter the element takes; the message suggests the closest one:
    unknown parameter `inertai` for rigid `n1`; did you mean `inertia`?",
    ),
    c(
        "E0208",
        "duplicate parameter",
        "A parameter, section or statement is given twice in one
block. Keep one. (A motor's own value does override its motor type's: that is not a duplicate.)",
    ),
    c(
        "E0209",
        "cyclic definition",
        "A constant or design variable is defined in terms of itself,
directly or through other constants:
    const a = 2 * b
    const b = a + 1     // a -> b -> a",
    ),
    c(
        "E0210",
        "unknown keyword value",
        "A setting takes one of a few words (`connection = star`,
`dofs = planar`, `kind = internal`); the value is none of them. The help lists the words.",
    ),
    c(
        "E0211",
        "reserved name",
        "`ground` (the fixed frame) and `pi` cannot be declared.",
    ),
    c(
        "E0301",
        "wrong dimension",
        "A value has the wrong physical dimension for its parameter.
The message shows what was expected and what was found:
    expected a torsional stiffness (N*m/rad), found a stiffness (N/m)
drivec treats the angle as a dimension of its own, so N*m/rad differs from N*m, and an angular
speed (rad/s, rpm) differs from a frequency (Hz): `50 Hz` cannot silently become 50 rad/s.
Multiply by `2*pi rad` to turn a frequency into an angular speed.",
    ),
    c(
        "E0302",
        "unknown unit",
        "A unit name is not known. Units: m g t s min h A rad deg rev rpm
Hz N J W VA Pa V ohm (Ohm, Ω) H %, with the prefixes G M k c m u µ n on m g s A rad Hz N J W
VA Pa V ohm H. Units are case-sensitive: `mH` (millihenry), `MPa`, `kN`.
A name after a number is read as a unit: to multiply by a constant, write `2 * r`.",
    ),
    c(
        "E0303",
        "incompatible operands",
        "`+`, `-`, `min` and `max` need operands of one dimension:
`1 m + 2 s` has no meaning.",
    ),
    c(
        "E0304",
        "bad exponent or function argument",
        "An exponent must be a plain constant number,
and a quantity can only be raised to powers that leave whole powers of its units (`(4 m^2)^0.5`
is fine, `(2 m)^0.5` is not). `sin`, `cos`, `tan` take angles or plain numbers; `exp`, `ln`,
`atan` take plain numbers; `sqrt` needs even powers of units.",
    ),
    c(
        "E0306",
        "not a finite number",
        "An expression has no finite value: a division by zero, the
square root or logarithm of a negative number, an overflow.",
    ),
    c(
        "E0401",
        "impossible value",
        "A physical parameter has a value it cannot have: mass, inertia,
stiffness, resistance and inductance must be positive; damping, Lw and Rw cannot be negative.",
    ),
    c(
        "E0402",
        "value out of range",
        "A parameter lies outside its range: the pressure angle must be
in (0, 45) deg, the helix angle in [0, 90) deg, a shaft's bore below its diameter, a plot's mode
number within the mode count, an output window within the simulated time, `until` after `start`,
at most ten million output times on a simulation's `grid`.",
    ),
    c(
        "E0403",
        "nominal outside bounds",
        "A design variable's nominal lies outside its bounds:
    design k = 7e5 N*m/rad in 1e5 N*m/rad .. 6e5 N*m/rad",
    ),
    c(
        "E0404",
        "empty bounds",
        "The lower bound of a design variable (or of a window) is not below
its upper bound.",
    ),
    c(
        "E0405",
        "missing parameter",
        "A required parameter, section or name is missing; the message
names every missing one, with what it is. Some are required only by a DOF set: rigid elements need
`mass` in the planar and spatial DOF sets, and `inertia_y`, `inertia_z` in the spatial set.",
    ),
    c(
        "E0406",
        "not connected to the motor",
        "A part of the mechanism has no path of springs, shafts,
meshes or planetary sets to the motor's rotor in a DOF set the model is used in. Unconnected
parts are rigid-body modes nobody drives, usually a missing element or a wrong node name. In the
torsional set, a spring with only lateral stiffness transmits no torque.",
    ),
    c(
        "E0407",
        "motor drives nothing",
        "A motor has no `rotor = NODE`: the node whose torsion its
air-gap torque drives (a rigid element holding the rotor's inertia).",
    ),
    c(
        "E0408",
        "planetary assembly",
        "The teeth of a planetary set do not fit: coaxial sun and ring
need Zr = Zs + 2 Zp, and N equally spaced planets need (Zs + Zr) / N to be an integer. Without
teeth, the radii must satisfy r_ring = r_sun + 2 r_planet.",
    ),
    c(
        "E0409",
        "node without inertia",
        "A `node` gets mass from no rigid element and no shaft. Its
row of the mass matrix would be zero, and the equations of motion singular.",
    ),
    c(
        "E0410",
        "conflicting values",
        "The same quantity is given twice in ways that may disagree:
meshing gears with different pressure angles or helix angles, a gear's size given by teeth and
module and also by a radius, `mesh_stiffness` together with `sun_mesh_stiffness`.",
    ),
    c(
        "E0411",
        "integer or constant required",
        "Teeth, pole pairs, element counts and analysis
settings must be constants, and counts whole numbers; design variables vary continuously and
cannot bind them. A design variable's nominal and bounds are constants too.",
    ),
    c(
        "E0412",
        "no drive",
        "A file describes exactly one drive:
    drive conveyor {
        rigid rotor { inertia = 5 kg*m^2 }
        ...
    }",
    ),
    c(
        "E0413",
        "element joins a node to itself",
        "A spring, shaft or mesh has the same node at
both ends.",
    ),
    c(
        "E0414",
        "wrong form of value",
        "A value has the wrong shape: a list where a number is
expected, a simulation output such as `speed(n1)` inside a parameter, a missing `on NODE` or
`: A -- B`, a declaration where it does not belong. The help shows the expected form.",
    ),
    c(
        "E0415",
        "load direction unknown",
        "A constant or tabulated load brakes against the sense in
which its node turns when the motor drives the train, which drivec follows through the gear train
(external meshes reverse it). Without a motor, or through a planetary set with a turning ring,
it is open: say it with `direction = positive` or `direction = negative`.",
    ),
    c(
        "E0417",
        "output not in this DOF set",
        "An output needs coordinates the analysis does not
have: bearing forces and displacements need `dofs = planar` or `spatial`.",
    ),
    c(
        "E0450",
        "the matrices cannot be built",
        "`drivec modes` could not assemble the mass and stiffness matrices of the model in the DOF
set asked for. A model that `drivec check` accepts always assembles; the code is kept for
programs that call the library with systems of their own.",
    ),
    c(
        "E0451",
        "a matrix cannot be factored",
        "The modes need the mass matrix (the dense solver) or the stiffness plus the mass matrix
(the sparse one) factored. That fails when a coordinate has no inertia, or when the inertias span
more than double precision resolves (about 1e15): a principal inertia of 1 kg*m^2 beside one of
1e300 kg*m^2 in a turned body is lost in the other axis. The message names the coordinate where
it failed and where the largest inertia sits. Check the values against their units; a part that
heavy does not move in the modes, so fasten it to the ground instead.",
    ),
    c(
        "E0452",
        "stiffness over inertia overflows",
        "A coordinate's stiffness divided by its inertia (its frequency squared) is beyond the
largest double, about 1.8e308: a 1e9 N*m/rad spring on 1e-300 kg*m^2. The message names the
coordinate. Check both values against their units.",
    ),
    c(
        "E0453",
        "too many coordinates for the dense solver",
        "The dense eigensolver, which `drivec modes` uses when a third of the modes or more are
asked for, handles at most 6,000 coordinates (its cost grows with their cube). Ask for fewer
modes with `--count` (or the block's `count`) so that the sparse solver is used.",
    ),
    c(
        "E0454",
        "the eigensolver did not converge",
        "The dense solver's iteration, or the sparse solver's shift-invert Lanczos iteration, did
not converge. The sparse solver finds one mode of each frequency: where frequencies are equal (a
round shaft bends alike in y and z in the planar set, identical parallel branches) it cannot find
the second of a pair. Ask for fewer modes, or for a third of the coordinates or more, which the
dense solver computes.",
    ),
    c(
        "E0455",
        "a mode is not a finite number",
        "A mode's energy shares or eigenvalue sensitivities overflowed: an inertia of 1e-300
kg*m^2 gives shape components of 1e150, and a sensitivity to it squares them. The message names
the mode and the coordinate where its shape peaks. Check the inertias and stiffnesses there
against their units.",
    ),
    c(
        "W0430",
        "modes that rounding reaches",
        "The frequencies of some modes may be off by more than a millionth of their value, as the
message estimates (from each mode's residual over the computed modes). The cause is a coordinate
whose stiffness over its inertia is far above those modes' eigenvalues, by 1e20 or more: an
element far stiffer than the rest (a mesh of 1e32 N/m), or a part far lighter. drivec refines
the lowest modes against each element's own deflections, which keeps them exact up to such
ratios; beyond, rounding reaches them. Give the element its real stiffness, or join the parts it
connects into one.",
    ),
    c(
        "E0418",
        "bad overlay",
        "An overlay (`--overlay FILE`, as `drivec optimize` writes) holds only `design`
declarations, each replacing the model's declaration of the same name, nominal and bounds. It
cannot add design variables or other entries.",
    ),
    c(
        "W0401",
        "unused design variable",
        "A design variable binds no parameter: varying it changes nothing, and its
sensitivities are zero. Bind it where it belongs (`torsion = k_safety`), or remove it. The
warning is held back while the file has errors, since a rejected parameter may be the one that
used it.",
    ),
    c(
        "W0402",
        "unused constant",
        "A constant is declared but never used. Often a misspelt use elsewhere; remove it if it
is not needed. Held back while the file has errors.",
    ),
    c(
        "W0403",
        "drive in pieces",
        "A drive without a motor (a gearbox studied on its own) falls apart into parts that no
element connects; each part adds rigid-body modes of its own. Connect the parts, or model
them as separate drives.",
    ),
    c(
        "W0404",
        "gear without mesh",
        "A gear meshes with no other gear: it adds nothing to the model (gears are massless;
their inertia belongs on their node's rigid element). Mesh it or remove it.",
    ),
    c(
        "W0406",
        "bounds reach a non-physical value",
        "A positive parameter (a stiffness, an inertia, a resistance...) is bound to a design
variable whose bounds would let it reach zero or below (estimated to first order, exact for a
linear binding such as `torsion = k`). The optimizer may go there; narrow the bounds.",
    ),
    c(
        "W0407",
        "gears off their centre distance",
        "Two meshing gears sit on nodes whose distance (in the plane across the shaft axis) differs
by more than 1 % from the centre distance their pitch radii make: r1 + r2 for an external mesh,
|r2 - r1| for an internal one. Either a position or a radius is wrong. The transverse pitch radius
of a helical gear is z m_n / (2 cos beta).",
    ),
    c(
        "W0405",
        "no analysis",
        "The file asks for no analysis (`simulate`, `modes`, `sensitivity`, `optimize`).
`drivec check` still checks the drive; add an analysis block to compute something:
    modes free { count = 10 }",
    ),
];

pub fn lookup(code: &str) -> Option<&'static CodeInfo> {
    let up = code.to_ascii_uppercase();
    CODES.iter().find(|c| c.code == up)
}
