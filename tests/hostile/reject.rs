//! Class 4 of issue 13: models that cannot be built (gears that cannot mesh, planets that
//! do not fit, loops whose ratios do not close, steady starts that cannot be), and likely
//! mistakes worth a warning. Each case runs `drivec check` on a small drive; the legal
//! neighbours of the mistakes (loops that close, unequal planets that fit) must stay clean.

use crate::harness::{run_all, Case, Class};

/// A drive of one motor on `n1` and the given elements, with a `modes` analysis.
fn drive(elements: &str) -> String {
    format!(
        "import motors.sc15_400v\nimport materials.steel\n\ndrive d {{\n    \
         rigid n1 {{ inertia = 0.1 kg*m^2 }}\n    rigid n2 {{ inertia = 0.4 kg*m^2 }}\n    \
         rigid n3 {{ inertia = 0.9 kg*m^2 }}\n    motor m1: sc15_400v {{ rotor = n1 }}\n{elements}\n}}\n\n\
         modes free {{ count = 3 }}\n"
    )
}

/// Spur gear `name` on `node` with `teeth` and `module`.
fn gear(name: &str, node: &str, teeth: u32, module: &str) -> String {
    format!("    gear {name} on {node} {{ teeth = {teeth}, module = {module}, pressure_angle = 20 deg }}\n")
}

fn mesh(name: &str, a: &str, b: &str, extra: &str) -> String {
    format!("    mesh {name}: {a} -- {b} {{ stiffness = 1e9 N/m{extra} }}\n")
}

fn spring(name: &str, a: &str, b: &str) -> String {
    format!("    spring {name}: {a} -- {b} {{ torsion = 5e4 N*m/rad }}\n")
}

/// n1 to n2 by a 20:20 mesh and n2 to n3 by a spring: a connected drive to add to.
fn chain() -> String {
    gear("za", "n1", 20, "5 mm")
        + &gear("zb", "n2", 20, "5 mm")
        + &mesh("mab", "za", "zb", "")
        + &spring("s23", "n2", "n3")
}

/// A fixed-ring set on n1 (sun) and n3 (carrier) with `planets` (header and body) and set
/// properties.
fn planetary(sun: u32, ring: &str, planets: &str, set: &str) -> String {
    drive(&format!(
        "    spring s12: n1 -- n2 {{ torsion = 5e4 N*m/rad }}\n    planetary p1 {{\n        \
         sun on n2 {{ teeth = {sun} }}\n        {ring}\n        {planets}\n        \
         carrier on n3\n        {set}\n    }}\n"
    ))
}

const SET: &str = "module = 6 mm, pressure_angle = 20 deg, mesh_stiffness = 2e9 N/m";
const FIXED_84: &str = "ring fixed { teeth = 84 }";

fn planets(n: u32, teeth: u32, angles: &str) -> String {
    format!(
        "planets {n} {{ teeth = {teeth}, mass = 17 kg, inertia = 0.079 kg*m^2, bearing = 1e9 N/m{angles} }}"
    )
}

fn check(name: &str, text: String) -> Case {
    Case::new(Class::Reject, name)
        .file("m.drive", text)
        .args("check m.drive")
}

fn error(name: &str, code: &str, text: String) -> Case {
    check(name, text).exit(1).code(code)
}

fn warning(name: &str, code: &str, text: String) -> Case {
    check(name, text).exit(0).code(code)
}

fn clean(name: &str, text: String) -> Case {
    check(name, text)
        .exit(0)
        .stderr_lacks("warning[")
        .stderr_lacks("error[")
}

fn gear_cases() -> Vec<Case> {
    let pair = |a: &str, b: &str, extra: &str| {
        drive(&(a.to_string() + b + &mesh("m12", "za", "zb", extra) + &spring("s23", "n2", "n3")))
    };
    vec![
        error("modules 8 mm and 5 mm", "E0419", pair(&gear("za", "n1", 23, "8 mm"), &gear("zb", "n2", 97, "5 mm"), "")),
        error("modules 8 m and 8 mm", "E0419", pair(&gear("za", "n1", 23, "8 m"), &gear("zb", "n2", 97, "8 mm"), "")),
        error(
            "helical gears of different normal modules",
            "E0419",
            pair(
                "    gear za on n1 { teeth = 23, module = 8 mm, helix = 12 deg, pressure_angle = 20 deg }\n",
                "    gear zb on n2 { teeth = 97, module = 6 mm, helix = 12 deg }\n",
                "",
            ),
        ),
        error(
            "helical gears of different helix angles",
            "E0410",
            pair(
                "    gear za on n1 { teeth = 23, module = 8 mm, helix = 12 deg, pressure_angle = 20 deg }\n",
                "    gear zb on n2 { teeth = 97, module = 8 mm, helix = 15 deg }\n",
                "",
            ),
        ),
        error("internal pair of equal teeth", "E0420", pair(&gear("za", "n1", 40, "5 mm"), &gear("zb", "n2", 40, "5 mm"), ", kind = internal")),
        error(
            "internal pair of equal radii",
            "E0420",
            pair(
                "    gear za on n1 { radius = 0.1 m, pressure_angle = 20 deg }\n",
                "    gear zb on n2 { radius = 100 mm }\n",
                ", kind = internal",
            ),
        ),
        clean("internal pair of 20 and 40 teeth", pair(&gear("za", "n1", 20, "5 mm"), &gear("zb", "n2", 40, "5 mm"), ", kind = internal")),
        error(
            "the same pair meshed twice",
            "E0421",
            drive(&(chain() + &mesh("again", "za", "zb", ""))),
        ),
        error(
            "the same pair meshed twice the other way round",
            "E0421",
            drive(&(chain() + &mesh("again", "zb", "za", ""))),
        ),
        error(
            "a mesh between gears on one node",
            "E0413",
            drive(&(chain() + &gear("zc", "n1", 30, "5 mm") + &mesh("self", "za", "zc", ""))),
        ),
        warning("a spur pinion of 11 teeth", "W0408", pair(&gear("za", "n1", 11, "8 mm"), &gear("zb", "n2", 97, "8 mm"), "")),
        warning(
            "a helical pinion of 8 teeth",
            "W0408",
            pair(
                "    gear za on n1 { teeth = 8, module = 8 mm, helix = 30 deg, pressure_angle = 20 deg }\n",
                "    gear zb on n2 { teeth = 97, module = 8 mm, helix = 30 deg }\n",
                "",
            ),
        ),
        clean("a spur pinion of 14 teeth", pair(&gear("za", "n1", 14, "8 mm"), &gear("zb", "n2", 97, "8 mm"), "")),
        error(
            "a helix of 90 degrees",
            "E0402",
            pair(
                "    gear za on n1 { teeth = 23, module = 8 mm, helix = 90 deg, pressure_angle = 20 deg }\n",
                &gear("zb", "n2", 97, "8 mm"),
                "",
            ),
        ),
    ]
}

fn planetary_cases() -> Vec<Case> {
    let with_angles = |list: &str| planets(4, 30, &format!(", angles = [{list}]"));
    vec![
        error("six planets that overlap", "E0422", planetary(24, FIXED_84, &planets(6, 30, ""), SET)),
        error(
            "three planets 60 deg apart",
            "E0422",
            planetary(24, FIXED_84, &planets(3, 30, ", angles = [0 deg, 60 deg, 180 deg]"), SET),
        ),
        error(
            "planets overlapping by their radii",
            "E0422",
            planetary(
                24,
                "ring fixed { radius = 0.25 m }",
                "planets 5 { radius = 0.1 m, mass = 17 kg, inertia = 0.079 kg*m^2, bearing = 1e9 N/m }",
                "pressure_angle = 20 deg, mesh_stiffness = 2e9 N/m",
            )
            .replace("sun on n2 { teeth = 24 }", "sun on n2 { radius = 0.05 m }"),
        ),
        error(
            "two planets at 120 and 480 deg",
            "E0423",
            planetary(24, FIXED_84, &planets(3, 30, ", angles = [0 deg, 120 deg, 480 deg]"), SET),
        ),
        error(
            "two planets at 0 deg",
            "E0423",
            planetary(24, FIXED_84, &with_angles("0 deg, 0 deg, 180 deg, 270 deg"), SET),
        ),
        error(
            "a planet at 95 deg breaks the assembly condition",
            "E0408",
            planetary(24, FIXED_84, &with_angles("0 deg, 95 deg, 180 deg, 270 deg"), SET),
        ),
        clean(
            "unequal planets at multiples of 360 deg / 108",
            planetary(24, FIXED_84, &with_angles("0 deg, 93.3333 deg, 180 deg, 270 deg"), SET),
        ),
        error(
            "five equally spaced planets, 108 teeth",
            "E0408",
            planetary(30, "ring fixed { teeth = 78 }", &planets(5, 24, ""), SET),
        ),
        clean(
            "five planets at the angles the help offers",
            planetary(
                30,
                "ring fixed { teeth = 78 }",
                &planets(5, 24, ", angles = [0 deg, 73.3333 deg, 143.3333 deg, 216.6667 deg, 286.6667 deg]"),
                SET,
            ),
        ),
        error("ring teeth that do not fit", "E0408", planetary(24, "ring fixed { teeth = 80 }", &planets(3, 30, ""), SET)),
        error(
            "sun and carrier on one node",
            "E0413",
            planetary(24, FIXED_84, &planets(3, 30, ""), SET).replace("carrier on n3", "carrier on n2"),
        ),
        error(
            "a turning ring on the carrier's node",
            "E0413",
            planetary(24, "ring on n3 { teeth = 84 }", &planets(3, 30, ""), SET),
        ),
        error(
            "a torsional set without planet masses",
            "E0405",
            planetary(
                24,
                FIXED_84,
                "planets 3 { teeth = 30, inertia = 0.079 kg*m^2, bearing = 1e9 N/m }",
                SET,
            ),
        ),
        error(
            "a gear pair that holds the carrier of a differential",
            "E0424",
            planetary(24, "ring on n1 { teeth = 84 }", &planets(3, 30, ""), SET)
                .replace("    spring s12: n1 -- n2 { torsion = 5e4 N*m/rad }\n", "")
                .replace(
                    "    planetary p1",
                    &(gear("zs", "n2", 20, "5 mm") + &gear("zr", "n1", 70, "5 mm") + &mesh("tie", "zs", "zr", "") + "    planetary p1"),
                ),
        ),
        clean(
            "a differential locked by a spring from ring to carrier",
            planetary(24, "ring on n1 { teeth = 84 }", &planets(3, 30, ""), SET)
                .replace("spring s12: n1 -- n2", "spring s13: n1 -- n3"),
        ),
    ]
}

fn loop_cases() -> Vec<Case> {
    let three = gear("z1", "n1", 20, "5 mm")
        + &gear("z2", "n2", 20, "5 mm")
        + &gear("z3", "n3", 20, "5 mm");
    let ring3 = three.clone()
        + &mesh("m12", "z1", "z2", "")
        + &mesh("m23", "z2", "z3", "")
        + &mesh("m31", "z3", "z1", "");
    let four = drive(&format!(
        "    rigid n4 {{ inertia = 0.2 kg*m^2 }}\n{three}{}{}{}{}{}",
        gear("z4", "n4", 20, "5 mm"),
        mesh("m12", "z1", "z2", ""),
        mesh("m23", "z2", "z3", ""),
        mesh("m34", "z3", "z4", ""),
        mesh("m41", "z4", "z1", "")
    ));
    let two_to_one = gear("z1", "n1", 20, "5 mm") + &gear("z2", "n2", 40, "5 mm");
    let stages = |second: u32| {
        gear("z1", "n1", 20, "5 mm")
            + &gear("z2", "n2", 40, "5 mm")
            + &gear("z3", "n2", second, "5 mm")
            + &gear("z4", "n3", 20, "5 mm")
            + &mesh("m12", "z1", "z2", "")
            + &mesh("m34", "z3", "z4", "")
            + &spring("bypass", "n1", "n3")
    };
    vec![
        error("three external gears in a ring", "E0424", drive(&ring3)),
        clean("four external gears of one size in a ring", four),
        error(
            "a 2:1 mesh beside a 1:1 spring",
            "E0424",
            drive(&(two_to_one.clone() + &mesh("m12", "z1", "z2", "") + &spring("s", "n1", "n2") + &spring("s23", "n2", "n3"))),
        ),
        error(
            "a 2:1 internal mesh beside a 1:1 spring",
            "E0424",
            drive(&(two_to_one.clone() + &mesh("m12", "z1", "z2", ", kind = internal") + &spring("s", "n1", "n2") + &spring("s23", "n2", "n3"))),
        ),
        error(
            "a 2:1 mesh beside a shaft",
            "E0424",
            drive(&(two_to_one.clone()
                + &mesh("m12", "z1", "z2", "")
                + "    shaft sh: n1 -- n2 { length = 0.5 m, diameter = 60 mm, material = steel, elements = 3 }\n"
                + &spring("s23", "n2", "n3"))),
        ),
        clean("two stages of 2:1 and 1:2 beside a spring", drive(&stages(40))),
        error("two stages of 2:1 and 1:1 beside a spring", "E0424", drive(&stages(20))),
        clean(
            "a braking load behind a train of 1,500 stages of 2:1",
            long_train(1500, "    load l on t1500 { torque = 10 N*m }\n"),
        ),
        error(
            "a spring across a train of 1,500 stages of 2:1",
            "E0424",
            long_train(1500, &spring("across", "n1", "t1500")),
        ),
        clean(
            "a spring without torsion beside a 2:1 mesh",
            drive(&(two_to_one + &mesh("m12", "z1", "z2", "") + "    spring lat: n1 -- n2 { radial = 1e8 N/m }\n" + &spring("s23", "n2", "n3"))),
        ),
    ]
}

/// `stages` gear stages of 2:1 from n1 on: speeds spread over 2^-stages, beyond f64.
fn long_train(stages: usize, closing: &str) -> String {
    let mut t = String::new();
    for i in 0..stages {
        let (a, b) = (format!("t{i}"), format!("t{}", i + 1));
        if i > 0 {
            t += &format!("    rigid {a} {{ inertia = 1 kg*m^2 }}\n");
        }
        t += &gear(&format!("p{i}"), if i == 0 { "n1" } else { &a }, 20, "5 mm");
        t += &gear(&format!("w{i}"), &b, 40, "5 mm");
        t += &mesh(&format!("g{i}"), &format!("p{i}"), &format!("w{i}"), "");
    }
    t += &format!("    rigid t{stages} {{ inertia = 1 kg*m^2 }}\n{closing}");
    drive(&(t + &spring("s12", "n1", "n2") + &spring("s23", "n2", "n3")))
}

fn motor_cases() -> Vec<Case> {
    let second = |extra: &str, teeth: u32| {
        drive(&format!(
            "{}{}{}    motor m2: sc15_400v {{ rotor = n2{extra} }}\n{}",
            gear("za", "n1", 20, "5 mm"),
            gear("zb", "n2", teeth, "5 mm"),
            mesh("mab", "za", "zb", ""),
            spring("s23", "n2", "n3")
        ))
    };
    let idler = drive(&format!(
        "{}{}{}{}{}    motor m3: sc15_400v {{ rotor = n3 }}\n",
        gear("za", "n1", 20, "5 mm"),
        gear("zb", "n2", 30, "5 mm"),
        gear("zc", "n3", 20, "5 mm"),
        mesh("mab", "za", "zb", ""),
        mesh("mbc", "zb", "zc", "")
    ));
    vec![
        error(
            "two motors across one external mesh",
            "E0426",
            second("", 20),
        ),
        warning(
            "two 4-pole motors across an idler of ratio 2",
            "W0413",
            idler.replace("zc on n3 { teeth = 20", "zc on n3 { teeth = 40"),
        ),
        clean("two motors across an idler of ratio 1", idler),
    ]
}

/// The tutorial drive with its simulation and supply changed.
fn tutorial(replace: &[(&str, &str)]) -> String {
    let mut t = crate::TWO_INERTIA.to_string();
    for (a, b) in replace {
        assert!(t.contains(a), "the tutorial holds {a:?}");
        t = t.replacen(a, b, 1);
    }
    t
}

fn timing_cases() -> Vec<Case> {
    let steady = ("until = 3 s", "until = 3 s, initial = steady");
    let late = ("switch_on = 0 s", "switch_on = 1 s");
    vec![
        error("a steady start with the motor switched on at 1 s", "E0425", tutorial(&[steady, late])),
        clean("a steady start with the motor switched on at 0 s", tutorial(&[steady])),
        error(
            "a steady start of a drive without a motor",
            "E0425",
            "drive d {\n    rigid a { inertia = 1 kg*m^2 }\n    rigid b { inertia = 2 kg*m^2 }\n    \
             spring s: a -- b { torsion = 1e4 N*m/rad }\n}\nsimulate s1 { until = 1 s, initial = steady }\n"
                .to_string(),
        ),
        error(
            "a steady start of a drive held to ground",
            "E0425",
            tutorial(&[steady, ("    load fan_torque", "    spring hold: impeller -- ground { torsion = 1e5 N*m/rad }\n    load fan_torque")]),
        ),
        error(
            "a steady start through a free differential",
            "E0425",
            planetary(24, "ring on n1 { teeth = 84 }", &planets(3, 30, ""), SET)
                .replace("modes free { count = 3 }", "simulate s1 { until = 1 s, initial = steady }")
                .replace("    spring s12: n1 -- n2 { torsion = 5e4 N*m/rad }\n", "    rigid n4 { inertia = 1 kg*m^2 }\n    spring s42: n4 -- n2 { torsion = 5e4 N*m/rad }\n")
                .replace("rotor = n1", "rotor = n4"),
        ),
        warning("the motor switched on after `until`", "W0410", tutorial(&[("switch_on = 0 s", "switch_on = 5 s")])),
        warning(
            "a voltage dip after every simulation",
            "W0410",
            tutorial(&[("switch_on = 0 s", "switch_on = 0 s, voltage_dip = 70 % at 4 s for 100 ms")]),
        ),
        warning("a load step after every simulation", "W0410", tutorial(&[("fan = 144 N*m at 1459 rpm", "fan = 144 N*m at 1459 rpm, step = +30 % at 12 s")])),
        clean("a load step within the simulation", tutorial(&[("fan = 144 N*m at 1459 rpm", "fan = 144 N*m at 1459 rpm, step = +30 % at 2 s")])),
        warning(
            "a simulation of a drive without a motor",
            "W0409",
            "drive d {\n    rigid a { inertia = 1 kg*m^2 }\n    rigid b { inertia = 2 kg*m^2 }\n    \
             spring s: a -- b { torsion = 1e4 N*m/rad }\n    load l on b { torque = 10 N*m, direction = positive }\n}\n\
             simulate s1 { until = 1 s }\n"
                .to_string(),
        ),
        warning(
            "a simulation of a drive without a motor or load",
            "W0409",
            "drive d {\n    rigid a { inertia = 1 kg*m^2 }\n    rigid b { inertia = 2 kg*m^2 }\n    \
             spring s: a -- b { torsion = 1e4 N*m/rad }\n}\nsimulate s1 { until = 1 s }\n"
                .to_string(),
        ),
        check("modes of a gearbox without a motor", crate::PLANETARY.to_string()).exit(0).stderr_lacks("W0409"),
    ]
}

fn unused_constant_cases() -> Vec<Case> {
    let with = |decl: &str| format!("{decl}\n") + &drive(&chain());
    vec![
        error(
            "an unused constant adding metres and seconds",
            "E0303",
            with("const x = 1 m + 1 s"),
        ),
        error(
            "an unused constant naming nothing",
            "E0201",
            with("const x = 2 * nothing"),
        ),
        error(
            "an unused constant that overflows",
            "E0306",
            with("const x = 1e300 * 1e300"),
        ),
        warning(
            "an unused constant that is fine",
            "W0402",
            with("const x = 1 m + 2 mm"),
        ),
    ]
}

fn shaft_and_design_cases() -> Vec<Case> {
    let shafts = |d2: &str, l2: &str| {
        drive(&format!(
            "    shaft s1: n1 -- n2 {{ length = 0.5 m, diameter = 140 mm, material = steel }}\n    \
             shaft s2: n2 -- n3 {{ length = {l2}, diameter = {d2}, material = steel }}\n    \
             rigid n4 {{ inertia = 1 kg*m^2 }}\n    \
             shaft s3: n3 -- n4 {{ length = 0.6 m, diameter = 150 mm, material = steel }}\n"
        ))
    };
    let designed = |design: &str, use_it: &str| {
        format!("{design}\n") + &drive(&(chain().replace("torsion = 5e4 N*m/rad", use_it)))
    };
    let fan = |bounds: &str| {
        tutorial(&[
            (
                "design k_c = 12 kN*m/rad",
                &format!("design w_fan = 1459 rpm in {bounds}\ndesign k_c = 12 kN*m/rad"),
            ),
            ("fan = 144 N*m at 1459 rpm", "fan = 144 N*m at w_fan"),
        ])
    };
    vec![
        warning(
            "a 140 m shaft between 140 mm ones",
            "W0411",
            shafts("140 m", "0.5 m"),
        ),
        warning(
            "a 500 m shaft beside 0.5 m ones",
            "W0411",
            shafts("145 mm", "500 m"),
        ),
        error(
            "a shaft's beam theory misspelled",
            "E0210",
            shafts("145 mm", "0.5 m").replace(
                "diameter = 145 mm, material = steel",
                "diameter = 145 mm, material = steel, beam = timoshenko_beam",
            ),
        ),
        error(
            "G a tenth of steel's in a slender shaft: nu = 12",
            "E0434",
            shafts("145 mm", "5 m").replace(
                "diameter = 145 mm, material = steel",
                "diameter = 145 mm, material = steel, G = 8.1 GPa",
            ),
        ),
        clean(
            "a slender shaft named Timoshenko",
            shafts("145 mm", "5 m").replace(
                "diameter = 145 mm, material = steel",
                "diameter = 145 mm, material = steel, beam = timoshenko",
            ),
        ),
        clean(
            "shafts of 140 mm and 600 mm",
            shafts("600 mm", "0.5 m").replace("diameter = 150 mm", "diameter = 600 mm"),
        ),
        warning(
            "percent bounds of a negative nominal",
            "W0412",
            designed(
                "design t = -50 N*m in 80 % .. 120 %",
                "torsion = 5e4 N*m/rad",
            )
            .replace(
                "rotor = n1 }",
                "rotor = n1 }\n    load l on n3 { torque = t }",
            ),
        ),
        warning(
            "a stiffness bound from -100 %",
            "W0406",
            designed("design k = 5e4 N*m/rad in -100 % .. 150 %", "torsion = k"),
        ),
        warning(
            "a stiffness bound from 0 %",
            "W0406",
            designed("design k = 5e4 N*m/rad in 0 % .. 150 %", "torsion = k"),
        ),
        warning(
            "a stiffness bound from 0.01 %",
            "W0406",
            designed("design k = 5e4 N*m/rad in 0.01 % .. 150 %", "torsion = k"),
        ),
        clean(
            "a stiffness bound from 10 %",
            designed("design k = 5e4 N*m/rad in 10 % .. 150 %", "torsion = k"),
        ),
        warning(
            "a fan speed bound from -100 %",
            "W0406",
            fan("-100 % .. 120 %"),
        ),
        warning(
            "a dip duration bound from 0 %",
            "W0406",
            tutorial(&[
                (
                    "design k_c = 12 kN*m/rad",
                    "design t_dip = 100 ms in 0 % .. 200 %\ndesign k_c = 12 kN*m/rad",
                ),
                (
                    "switch_on = 0 s",
                    "switch_on = 0 s, voltage_dip = 70 % at 1 s for t_dip",
                ),
            ]),
        ),
    ]
}

#[test]
fn models_that_cannot_be_built() {
    let cases: Vec<Case> = [
        gear_cases(),
        planetary_cases(),
        loop_cases(),
        motor_cases(),
        timing_cases(),
        shaft_and_design_cases(),
        unused_constant_cases(),
    ]
    .into_iter()
    .flatten()
    .collect();
    assert!(cases.len() >= 40, "{} reject cases", cases.len());
    run_all(cases);
}
