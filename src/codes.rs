//! Every diagnostic code, with its title and the explanation `drivec explain CODE` prints.
//! Codes by phase: E01xx syntax, E02xx names, E03xx units, E04xx model; W04xx warnings
//! (`CODES`, the checks'). The commands that compute have theirs in `RUN_CODES`: E045x modes,
//! E046x assembly, E05xx simulation, E06xx optimization, W06xx their warnings.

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
of an element a few lines above, or one is doubled inside it. A `/*` comment that is never
closed is reported so too: it hides the rest of the file, so it is the only error reported.",
    ),
    c(
        "E0103",
        "number out of range",
        "A number does not fit a 64-bit float: above about 1.8e308, or so small (below about 2.2e-308,
the smallest normal float) that it would lose its digits or silently become zero. Check the
exponent: `2.1e5`, not `2.1e500`. An index such as `s1[2]` beyond 64 bits is out of range too.",
    ),
    c(
        "E0104",
        "not UTF-8",
        "The file is not valid UTF-8 text. drivec reads .drive files as UTF-8 (units such as `µm`
and `Ω` need it); the error points at the first byte that is not. Save the file as UTF-8.",
    ),
    c(
        "E0105",
        "brackets nested too deeply",
        "`(`, `[` and `{` together nest at most 32 deep; the error points at the bracket that opens
the 33rd level. A real file nests a few levels (a property inside a block inside the drive is
two; the shipped examples reach four). Deeper nesting is generated or hostile text, and drivec refuses it before parsing, so that
no input can exhaust the parser's stack. Name inner parts with `const` declarations:
    const r = sqrt(J / m)
    const k = G * pi * (2 * r)^4 / 32 / l",
    ),
    c(
        "E0106",
        "control character",
        "The source holds a control character (U+0000 to U+001F other than tab and line ends,
U+007F, U+0080 to U+009F) outside a comment, a terminal escape sequence such as `\\u{1b}[31m`,
or, anywhere, a bidirectional-text control (U+202A to U+202E, U+2066 to U+2069, U+200E,
U+200F, U+061C), which makes the text display in another order than it is read. Delete it.
Diagnostics show such characters escaped (`\\u{1b}`), never raw.",
    ),
    c(
        "E0107",
        "look-alike character",
        "A character looks like one the language uses but is another: the Ohm sign U+2126 for
the Omega U+03A9 of `kΩ`, the Greek mu U+03BC for the micro sign U+00B5 of `µm`, a no-break or
thin space for a space, `×` or `·` for `*`, a dash or the minus sign U+2212 for `-` or `--`,
smart quotes, `²` for `^2`, full-width forms (`＝`, `１２`), a Cyrillic or Greek letter that
looks Latin. The message names the character by its code point and says what to write.
Editors and word processors insert most of these on their own; retype the character.",
    ),
    c(
        "E0108",
        "character outside the syntax",
        "Names, numbers and operators are ASCII; units may also use `µ`, `Ω` and `°`. Any other
character (`β`, `→`, letters of other scripts) is read only in comments. Write names in ASCII
(`beta`), or move the text into a comment (`// ...`).",
    ),
    c(
        "E0109",
        "too many errors",
        "drivec shows at most 100 diagnostics of a run, errors before warnings, each in source
order, and then this one, which says how many more there are and where the first of them is.
Past 50 syntax errors in one file, the parser stops reporting them one by one (most are
follow-ons of the first). Fix the errors shown and check again.",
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
        "`ground` (the fixed frame) and `pi` cannot be declared: every file means the same by
them. Choose another name, such as `ground_frame` or `pi_value`.",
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
        "An expression has no finite value: a division by zero, the square root or logarithm of
a negative number, a fractional power of a negative number, or an operation whose result
overflows (beyond about 1.8e308): `1e308 kg*m^2 * 10`, `exp(1000)`, `1e308 km` in m. The
message names the operation. Its derivative with respect to a design variable must be finite
too (`sqrt(x)` at x = 0 is infinitely steep).",
    ),
    c(
        "E0307",
        "underflow",
        "An operation on nonzero values gives a result below the smallest normal 64-bit float
(about 2.2e-308), which would lose its digits or become zero: `1e-200 m * 1e-200`,
`exp(-1000)`, `1e-300 nm` in m. No quantity of a drive is that small; check the exponents and
the units, or write `0` if zero is meant.",
    ),
    c(
        "E0308",
        "exponent out of range",
        "The exponents of kg, m, s, A and rad in a unit or in a value's dimension lie between -64
and 64: `s^65` is refused, and so is `(1 m)^40 * (1 m)^40`. Real units need exponents up to
about 4.",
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
need Zr = Zs + 2 Zp, and N equally spaced planets need (Zs + Zr) / N to be an integer. Planets
at explicit `angles` each need (Zs + Zr) x (angle - first planet's angle) / 360 deg to be whole
(to a thousandth of a tooth pitch): there the planet's teeth fit between the sun's and the
ring's. Without teeth, the radii must satisfy r_ring = r_sun + 2 r_planet.",
    ),
    c(
        "E0409",
        "node without inertia",
        "A `node` gets mass from no rigid element and no shaft. Its
row of the mass matrix would be zero, and the equations of motion singular. In a drive
analysed in the torsional set alone, a node rigidly meshed (`stiffness = rigid`) to a part with
inertia is exempt: the constraint makes the two one coordinate.",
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
both ends, so it can carry nothing, or two members of a planetary set (sun, carrier, turning
ring) sit on one node. Name the two nodes an element joins: `spring c: n1 -- n2`.",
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
        "E0418",
        "bad overlay",
        "An overlay (`--overlay FILE`, as `drivec optimize` writes) holds only `design`
declarations, each replacing the model's declaration of the same name, nominal and bounds. It
cannot add design variables or other entries.",
    ),
    c(
        "E0419",
        "gears of different modules",
        "Two meshing gears given by teeth and module have different modules. Gears mesh only with
the same normal module, the same normal pressure angle and the same helix angle (of opposite
hands for an external pair, same hand for an internal one):
    gear z1 on n3 { teeth = 23, module = 8 mm }
    gear z2 on n4 { teeth = 97, module = 5 mm }    // cannot mesh with z1
The pressure and helix angles are shared by the pair already (E0410 when they disagree); the
hand of the helix is not part of the language, so it is not checked.",
    ),
    c(
        "E0420",
        "internal pair of one size",
        "An internal mesh (`kind = internal`) pairs a pinion with a larger ring gear around it.
Gears of the same number of teeth (or the same pitch radius) have no centre distance and
cannot form one. Give the ring more teeth, or make the mesh external.",
    ),
    c(
        "E0421",
        "gears meshed twice",
        "Two meshes join the same pair of gears. Their stiffnesses would add, as if the pair had
two contacts. Keep one mesh per pair, with the stiffness of the whole contact.",
    ),
    c(
        "E0422",
        "planets overlap",
        "Neighbouring planets of a planetary set are closer than their size allows: their
centres, 2 a sin(angle / 2) apart on the carrier arm a = r_sun + r_planet, must be more than
twice the tip radius apart (pitch radius + module; the pitch radius when the set has no module).
The help says how many planets of this size fit, or how far apart explicit `angles` must be.",
    ),
    c(
        "E0423",
        "planets at one angle",
        "Two planets of a planetary set have the same position angle (`angles`, modulo 360 deg).
Two planets cannot occupy one place on the carrier; give each its own angle.",
    ),
    c(
        "E0424",
        "loop that cannot turn",
        "Shafts, springs with a torsional stiffness, meshes and planetary sets form a loop whose
speed ratios do not multiply to 1: three external gears in a ring (each mesh reverses the
sense), a 2:1 mesh beside a 1:1 spring, two gear paths of different ratios between two nodes.
Real gears in such a loop jam; the model's elastic elements would wind up without end as the
drive turns. The message names the loop's elements and what each way round makes of the speed.
Loops that close are fine: a planetary set is one, and so are two paths of equal ratio.",
    ),
    c(
        "E0425",
        "no steady start",
        "A simulation with `initial = steady` starts from the operating point where the drive
turns as one body and the motors carry the load. That needs a motor, every motor switched on at
or before `start`, and a drive with exactly one rigid-body rotation: not held to ground by a
torsional spring, no planetary set with a turning ring left free. Otherwise start at rest
(`initial = rest`), which is a direct-on-line start at each motor's `switch_on`.",
    ),
    c(
        "E0426",
        "motors against each other",
        "Two motors that the gear train ties together turn their rotors in opposite senses (an
odd number of external meshes between them). A motor drives its rotor in the positive sense, so
their torques oppose. Connect them so that the rotors turn the same way, or drive with one.",
    ),
    c(
        "E0430",
        "a constraint that cannot be read",
        "A `require` statement of an `optimize` block bounds one measure of the drive:
`peak(OUTPUT)`, `crossing(OUTPUT, LEVEL)`, `final(OUTPUT)`, `steady(OUTPUT)`,
`steady(efficiency(MOTOR))`, `frequency(MODE)` or `frequencies`, by `<=` or `>=` with one limit, or by `in` or `outside` with a band
`LOWER .. UPPER`. `frequencies` (every elastic mode) only takes `outside`. A mode number is a
whole number from 1, as `drivec modes` numbers the modes, rigid-body modes included.",
    ),
    c(
        "E0431",
        "a limit without its measure's unit",
        "A constraint's limit carries the unit of what it limits: a current in A, a run-up time in
s, a frequency in Hz. A bare number is refused, since the same number means different things in
different units; a percentage is relative to the measure's value at the start point
(`require crossing(speed(n1), 1411 rpm) <= 110 %`: the run-up at most 10 % longer).",
    ),
    c(
        "E0432",
        "verification in the optimization's own DOF set",
        "`verify = planar` simulates the start and the optimum again on a fuller model than the
one the optimization runs on (the paper optimizes on the torsional model and verifies on the
transverse-torsional one). A set that is the simulation's own, or a smaller one, verifies
nothing: name a fuller set, or leave `verify` out.",
    ),
    c(
        "E0433",
        "a steady operating point without a motor",
        "`steady(OUTPUT)` is the output at the operating point where the motors carry the load at
constant speed. A drive without a motor has none: bound the run's `final(OUTPUT)` instead.",
    ),
    c(
        "E0434",
        "no physical Poisson's ratio",
        "A shaft's material has Poisson's ratio `nu = E / (2 G) - 1` above 0.5, which no isotropic
material has (steel 0.3, cast iron 0.26): it comes from a slip in `E` or `G`, such as
`G = 8.1 GPa` for 81 GPa, and would give the shaft a wrong torsional stiffness and, in a
Timoshenko shaft, a wrong shear coefficient (Cowper 1966 takes it from `nu`). Check both values
and their units.",
    ),
    c(
        "E0435",
        "coupled modes without a motor",
        "`motor = coupled` in a `modes` block asks for the modes of motor and mechanics together,
linearized at the steady operating point: the motor's electromagnetic stiffness and damping on
the torsional modes, and the circuits' own modes. A drive without a motor has none of them. Add
the motor, or compute the mechanical modes alone (`motor = none`, the default).",
    ),
    c(
        "E0436",
        "coupled modes at speeds",
        "A `modes` block asks for the electromechanical modes (`motor = coupled`, or `drivec
modes --motor`) and for the modes at speeds (`speeds`, a Campbell diagram). The coupled modes are
linearized at the one steady operating point; the Campbell diagram spins the mechanics alone
over a range of speeds. Give each its own `modes` block.",
    ),
    c(
        "E0427",
        "objective of mixed units",
        "A `peaks(...)` or `integral(...)` objective names outputs of different units, such as a
torque in N*m and a mesh force in N. A min-max over them would compare numbers of different
kinds, and the result would depend on the units chosen. Make them dimensionless:
    peaks(torque(safety)^2, force(m12)^2, count = 3, normalize = start)
divides each output's psi by the square of its largest |P| in the window at the start point of
the study (fixed while an optimization moves), and
    peaks(torque(safety)^2, force(m12)^2, count = 3, normalize = [10 kN*m, 2 MN])
by the square of a declared reference per output, in the outputs' order. Or study the outputs
in separate blocks.",
    ),
    c(
        "E0428",
        "normalization references that do not fit",
        "`normalize = [REF1, REF2, ...]` gives one reference per output of the objective, in the
outputs' order, each in its output's unit: `[10 kN*m, 2 MN]` for a torque and a force. The list
has a different length than the outputs, or a reference has another dimension than its output.
The message says which; `normalize = start` takes the references from the start point instead.",
    ),
    c(
        "E0446",
        "a rigid mesh with a damping",
        "`stiffness = rigid` makes a mesh a constraint: its gears' pitch points move together
along the line of action, so the mesh never deflects and the drive loses one coordinate. A
damping acts on a deflection the mesh does not have. Remove `damping`, or give the mesh its
stiffness (`stiffness = 1.6e9 N/m`) to model the contact's compliance and damping.",
    ),
    c(
        "E0447",
        "`rigid` declared as a name",
        "`stiffness = rigid` makes a mesh rigid: `rigid` is a word of the language there. A
constant or design variable of that name would make `stiffness = rigid` read as two things at
once, a stiffness value and the rigid constraint, so the declaration is an error. Rename it
(`k_rigid`) and write the new name where a stiffness is meant.",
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
        "A positive parameter (a stiffness, an inertia, a resistance, a speed or duration...) is
bound to a design variable whose bounds would let it reach zero or below, or nearly zero (a
thousandth of its nominal or less), as `in -100 % .. 150 %` or `in 0 % .. 200 %` do (estimated
to first order, exact for a linear binding such as `torsion = k`). The optimizer may go there;
narrow the bounds.",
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
        "W0408",
        "undercut teeth",
        "A standard (unshifted) gear has fewer teeth than can be cut without undercut: below
5/6 of z_g = 2 cos(beta) / sin^2(alpha_t) (14 teeth at 20 deg for spur gears, slight undercut
allowed), the cutter removes part of the tooth roots, which weakens the teeth and shortens the
contact. drivec has no profile shift; give the gear more teeth (a smaller module keeps its size)
or a larger pressure angle. Ring gears of internal meshes are not checked.",
    ),
    c(
        "W0409",
        "simulation without a motor",
        "A simulation runs a drive that has no motor. Nothing drives it: without loads every
output stays zero, with loads only they act. Add a motor, or study the drive alone with `modes`.",
    ),
    c(
        "W0410",
        "time after the simulation",
        "A motor is switched on at or after the end (`until`) of a simulation, so in that
simulation it never runs; or a supply event or a load step comes after every simulation has
ended, so no simulation sees it. Usually a unit slip (`ms` for `s`) or an `until` too short.",
    ),
    c(
        "W0411",
        "shaft out of scale",
        "A shaft's diameter differs from the drive's typical shaft (the median of all) by more than
30 x, or its length by more than 300 x. A diameter grows with the cube root of the torque, so
even a gear train of ratio 1000 spreads diameters only about 10 x; a unit slip (m for mm) makes
1000 x. Check the value and its unit.",
    ),
    c(
        "W0412",
        "percent bounds of a negative nominal",
        "A design variable with a negative nominal has bounds in %. A percentage of a negative
value is negative, so `80 % .. 120 %` of -5 kN*m is -4 kN*m .. -6 kN*m: drivec takes it as
-6 kN*m .. -4 kN*m. Write the bounds in the unit to say which range is meant.",
    ),
    c(
        "W0413",
        "motors at mismatched speeds",
        "Two motors that the gear train ties together cannot both run near their synchronous
speeds (2 pi f / p): the ratio between their rotors differs by more than 5 % from the ratio of
their synchronous speeds, so one would run far from its rated slip and brake the other. Check
the pole pairs, the supply frequencies and the ratio of the gears between them.",
    ),
    c(
        "W0414",
        "a shaft's beam theory switches within the bounds",
        "A shaft without a `beam` key is Timoshenko where its slenderness `L / r_g` is below 75,
else Euler-Bernoulli. A design variable moves this shaft's length or diameters so that, somewhere
within the variable's bounds, the slenderness crosses 75 (a first-order estimate at the bounds):
there the default theory switches and the bending frequencies step by about 1 %, a jump an
optimization or a sensitivity check would see. Write `beam = timoshenko` (the more accurate
theory at any slenderness) or `beam = euler_bernoulli` in the shaft.",
    ),
    c(
        "W0405",
        "no analysis",
        "The file asks for no analysis (`simulate`, `modes`, `sensitivity`, `optimize`).
`drivec check` still checks the drive; add an analysis block to compute something:
    modes free { count = 10 }",
    ),
];

/// The codes of failures of the commands that compute (`modes`, `simulate`, `sensitivity`,
/// `optimize`, `matrices`): a whole analysis fails, so they carry no source position.
pub const RUN_CODES: &[CodeInfo] = &[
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
        "E0456",
        "coupled modes without a motor",
        "`drivec modes --motor` (or a block's `motor = coupled`) linearizes the motor with the
mechanics at the steady operating point. The drive has no motor, so there is nothing to couple:
compute the mechanical modes alone.",
    ),
    c(
        "E0457",
        "no operating point to linearize at",
        "The coupled modes are the eigenvalues of the drive linearized at its steady operating
point: every motor on, the drive turning as one body at the speed where the motors carry the
load (the same point a simulation's `initial = steady` starts from). The message gives the steady
solver's reason: a load the motors cannot carry at any speed, a drive that does not turn as one
body (parts that turn freely of each other, or a spring to ground), or torque curves that only
touch.",
    ),
    c(
        "E0458",
        "linearized drive cannot be solved",
        "The linearized drive is `B x' = J x` with `B` holding the motors' inductances and the
mass matrix. It is solved densely, so it may hold at most 3,000 states (currents plus twice the
coordinates), and `B` must be regular: every coordinate with mass or inertia, every motor with
positive inductances. Use the torsional DOF set for a large drive.",
    ),
    c(
        "E0459",
        "coupled eigenproblem without a solution",
        "The non-symmetric eigensolver did not converge, or two eigenvalues coincide so exactly
that their eigenvectors are not independent (a defective matrix, whose participation factors and
sensitivities are not defined). Values many orders of magnitude apart (a stiffness against its
unit) are the usual cause; identical parallel branches can be another.",
    ),
    c(
        "W0431",
        "coupled modes without sensitivities",
        "In the planar and spatial DOF sets a planetary set's stiffness turns with its carrier, and
the coupled modes freeze it at the operating point's angle (as the mechanical modes do). Their
eigenvalue sensitivities would need second derivatives through that angle, which are not
computed: the modes are given without them. The torsional set gives them.",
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
        "E0460",
        "cannot be assembled yet",
        "The model checks, but a part of it is something this version cannot assemble into
matrices for the analysis asked for (the message names it). Leave that part out of the model,
or run the analysis in another DOF set.",
    ),
    c(
        "E0461",
        "sparse matrix construction failed",
        "The sparse matrix library refused the assembled entries. This cannot happen for a model
that checks; report it with the file that gives it.",
    ),
    c(
        "E0462",
        "a rigid mesh removes a coordinate the simulation needs",
        "A rigid mesh (`stiffness = rigid`) eliminates one of its gears' rotations: that gear turns
as the other one's ratio says. drivec eliminates a gear's rotation that no motor, load or
planetary set acts on; when both gears' nodes carry one (two motors' rotors geared rigidly, a
motor's rotor on one gear and a load on the other), the simulation has no coordinate of its own
for one of them. `drivec modes` still computes the modes. Put the motor or the load on a node
joined to the gear's node by a shaft or a spring (its real coupling), or give the mesh its
stiffness.",
    ),
    c(
        "E0501",
        "cannot be simulated yet",
        "The model checks, but the simulation asks for something this version cannot simulate:
the message names it (an output of a part the simulation's DOF set does not hold, a motor on a
node without a rotation, the force of a rigid mesh, which is its constraint's reaction).
Simulate a model without it, or in another DOF set; a rigid mesh given its stiffness has a force.",
    ),
    c(
        "E0502",
        "no steady operating point",
        "`initial = steady` starts the simulation from the drive's steady operating point: every
motor switched on and turning at the speed where its air-gap torque carries the loads. It has
none when the loads exceed what the motors can give (above the breakdown torque), when a motor
is not switched on at the start, or when the drive does not turn as one body. The message says
which; otherwise start from rest with `initial = rest`.",
    ),
    c(
        "E0503",
        "step size collapsed",
        "The integrator had to shrink its step below the round-off of the time to meet the
tolerances. The model has a discontinuity there that is not an event (a load law with a kink,
a value that jumps), or it runs away (a load that does not brake, a motor without supply), or
the tolerances are tighter than the arithmetic allows. Loosen `rtol` and `atol`, or look at
the model at the time the message gives.",
    ),
    c(
        "E0504",
        "singular Newton matrix",
        "The integrator's Newton matrix is singular: some coordinate has neither mass nor
inertia nor stiffness to fix it, or a motor's inductance matrix is singular. The message names
the node or the motor. Give every node its inertia (and mass in planar and spatial models), and
every motor positive inductances.",
    ),
    c(
        "E0505",
        "state not finite",
        "The simulated state became infinite or not a number: the model diverges. Check the
signs of stiffnesses and damping, that loads brake against the motion, and that the values
have the units they should (a stiffness a thousand times too large makes a model stiff, not
unstable; a negative one makes it unstable).",
    ),
    c(
        "E0506",
        "step budget used up",
        "The simulation took `max_steps` accepted steps (ten million by default) before reaching
`until`. Something in the model moves far faster than the run is long: a supply frequency in
GHz, a stiffness in the wrong unit, a part without damping. Check the model's frequencies with
`drivec modes`; if the run is meant to be this long, raise `max_steps` in the simulate block.",
    ),
    c(
        "E0507",
        "the drive runs away",
        "A motor's rotor turned more than ten times faster than the synchronous speed of the
highest frequency its supply reaches. No motor drives its rotor there: a load drives the train
(a negative `torque`, which drives, of a size the motors cannot brake, or a value in the wrong
unit), so the simulation stops at once instead of running until its numbers overflow. Check the
signs and sizes of the loads: a braking torque is positive.",
    ),
    c(
        "E0508",
        "sensitivity to an event's time",
        "A sensitivity is asked to a design variable that sets the time of an event (a load step
`at t_step`, a supply switch-on or dip at a designed time). Moving an event in time makes the
state jump by a term this version does not compute, so such a sensitivity would be wrong. Leave
that variable out of `vary` (or simulate without `--sens`); its value may still be changed
between runs.",
    ),
    c(
        "E0601",
        "the model does not check at a trial point",
        "The optimization elaborates the model again at every trial point. At one inside the
design bounds the model has an error (a radius that becomes negative, a bound that a derived
value breaks). Narrow the design bounds to the values the model accepts.",
    ),
    c(
        "E0602",
        "no peak in the objective's window",
        "The objective's outputs have no local maximum of their square inside the objective's
window at the start values, so there is nothing to minimize. Usually the window ends before
anything happens: the motors are switched on after it. Move or widen the window, or check with
`drivec simulate` that the outputs move in it. The same holds for an `integral(...)` objective
whose outputs are all zero throughout the window. With `normalize = start`, an output that is
zero throughout the window at the start values has no reference to be divided by: move the
window, or declare the references with `normalize = [REF1, REF2, ...]`.",
    ),
    c(
        "W0601",
        "optimization stopped on an LP failure",
        "An optimization step's linear program could not be solved (infeasible, unbounded or a
numerical failure of the solver). The result is the best point found before it, and it is
reported, but it is not an optimum. Rerun with a smaller `move_limit`, or check that the design
variables' nominal values and bounds have sensible scales.",
    ),
    c(
        "E0603",
        "no feasible design point",
        "The start breaks a constraint and the optimization could not restore it: no step within
the move limits and the design bounds lowered the most violated constraint any further (or the
iteration limit came first). The result shown is the point nearest to feasibility that was found,
and its constraints say which limits still fail. Relax those limits, widen the design bounds,
vary more design variables, or raise `max_iterations`.",
    ),
    c(
        "E0604",
        "a constraint that cannot be measured",
        "A constraint's measure has no value at the start point: the run never reaches a
`crossing`'s level before it ends, or the model has fewer modes than `frequency(N)` asks for.
Lengthen the simulation, choose a level the output reaches, or number the mode as `drivec
modes` lists them.",
    ),
    c(
        "W0603",
        "the verification disagrees",
        "`verify = planar` simulated the start and the optimum again on the fuller model, and the
optimum is worse there than the start, or breaks a constraint there. The reduced model the
optimization ran on misses what drives that result (lateral motion of the shafts and bearings,
the gear meshes' lateral compliance): optimize on the fuller DOF set, or constrain what the
verification shows.",
    ),
    c(
        "W0602",
        "still running up at the end",
        "At the end of the objective's window (in `sensitivity` and `optimize`, at the start
point) or of the simulation (`drivec simulate`), a motor's rotor is more than 2 % of synchronous
speed below its steady operating speed under the supply and loads of that time: the drive is
still running up. The rest of the run-up, often with the largest peaks as the rotor passes its
breakdown speed, is not seen, so a design that only moves its peaks later looks better than it
is. Extend the window (and the simulation's `until`) past the run-up; the message gives the
rotor's speed and its steady speed.",
    ),
    c(
        "W0605",
        "re-simulated past a design bound",
        "`drivec sensitivity --resimulate` re-simulates each varied variable at its nominal times
(1 + increase). For this variable that value lies beyond the bound it declares (usually a
nominal at its upper bound, such as an optimum from an overlay). The run is done anyway, since
it checks the model's prediction and builds nothing, and its row is marked; the bounds stay as
declared. If the model is not meant to hold there, lower the study's `increase`.",
    ),
];

/// Every code, those of the checks first.
pub fn all() -> impl Iterator<Item = &'static CodeInfo> {
    CODES.iter().chain(RUN_CODES)
}

pub fn lookup(code: &str) -> Option<&'static CodeInfo> {
    let up = code.to_ascii_uppercase();
    all().find(|c| c.code == up)
}
