//! A drive still running up where the looked-at time ends (an objective's window, a run): the
//! peaks of the rest of the run-up, often the largest once the rotor nears its breakdown
//! speed, are then not seen. Each motor's rotor speed there is compared with its steady
//! operating speed under the supply and loads of that time.

use super::steady::{steady_speeds, SteadySpeed};
use super::Run;
use crate::model::*;
use serde::ser::{Serialize, SerializeStruct, Serializer};
use std::f64::consts::PI;
use std::fmt;

/// How far below its steady speed a rotor may be, as a fraction of synchronous speed, and
/// count as run up: within it the rotor is on the steep, stable part of its torque-speed curve
/// near the operating point (rated slips are 0.5-3 %), past the breakdown torque's peak.
pub const SETTLED: f64 = 0.02;

/// What ends at the time looked at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    /// The objective's window of a study.
    Window,
    /// The simulation.
    Run,
}

/// A motor whose rotor is still running up.
#[derive(Clone, Debug, PartialEq)]
pub struct RunningUp {
    pub motor: String,
    pub end: End,
    pub t: f64,
    /// The rotor's speed at `t` and its steady speed, rad/s.
    pub speed: f64,
    pub steady: f64,
    pub synchronous: f64,
}

impl RunningUp {
    pub fn code(&self) -> &'static str {
        "W0602"
    }

    pub fn hint(&self) -> String {
        match self.end {
            End::Window => format!(
                "a peak after {} s is not seen: extend the window (and the simulation's `until`) past the run-up",
                self.t
            ),
            End::Run => {
                "the run ends before the drive settles: raise `until` to see the whole run-up"
                    .into()
            }
        }
    }
}

fn rpm(w: f64) -> f64 {
    w * 30.0 / PI
}

impl fmt::Display for RunningUp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let end = match self.end {
            End::Window => "the objective's window",
            End::Run => "the simulation",
        };
        write!(
            f,
            "motor `{}` is still running up at the end of {end} ({} s): its rotor turns at {:.1} rpm ({:.4} rad/s), {:.1} % of synchronous speed below its steady {:.1} rpm ({:.4} rad/s)",
            self.motor,
            self.t,
            rpm(self.speed),
            self.speed,
            100.0 * (self.steady - self.speed) / self.synchronous,
            rpm(self.steady),
            self.steady
        )
    }
}

/// In JSON as the other warnings are: code, message, help, and the numbers.
impl Serialize for RunningUp {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut st = s.serialize_struct("RunningUp", 8)?;
        st.serialize_field("code", self.code())?;
        st.serialize_field("message", &self.to_string())?;
        st.serialize_field("help", &self.hint())?;
        st.serialize_field("motor", &self.motor)?;
        st.serialize_field("t", &self.t)?;
        st.serialize_field("speed", &self.speed)?;
        st.serialize_field("steady", &self.steady)?;
        st.serialize_field("synchronous", &self.synchronous)?;
        st.end()
    }
}

/// Adds each motor's rotor speed to `sim`'s outputs where it is not there, at the end (the
/// outputs before keep their indices); gives each motor's speed output.
pub fn speed_outputs(model: &Model, sim: &mut Simulate) -> Vec<usize> {
    model
        .motors
        .iter()
        .map(|m| {
            let q = Quantity::Speed(m.rotor);
            match sim.outputs.iter().position(|o| o.quantity == q) {
                Some(i) => i,
                None => {
                    sim.outputs.push(Output {
                        label: format!("speed({})", m.name),
                        quantity: q,
                    });
                    sim.outputs.len() - 1
                }
            }
        })
        .collect()
}

/// The motors of `run` still running up at `t`: more than `SETTLED` of synchronous speed below
/// their steady speed. `speeds` are their speed outputs. Nothing when the drive has no steady
/// operating point at `t` (it has nothing to settle to; the simulation says what happens).
pub fn check(
    model: &Model,
    sim: &Simulate,
    run: &Run,
    speeds: &[usize],
    t: f64,
    end: End,
) -> Vec<RunningUp> {
    let Ok(steady) = steady_speeds(model, sim, t) else {
        return Vec::new();
    };
    model
        .motors
        .iter()
        .zip(speeds)
        .zip(steady)
        .filter_map(
            |(
                (m, &o),
                SteadySpeed {
                    steady,
                    synchronous,
                },
            )| {
                let speed = at(&run.times, &run.outputs.get(o)?.values, t)?;
                (steady - speed > SETTLED * synchronous.abs()).then(|| RunningUp {
                    motor: m.name.clone(),
                    end,
                    t,
                    speed,
                    steady,
                    synchronous,
                })
            },
        )
        .collect()
}

/// `values` at `t`, linear between the output times.
fn at(times: &[f64], values: &[f64], t: f64) -> Option<f64> {
    let i = times.partition_point(|&x| x < t);
    match (i.checked_sub(1), times.get(i)) {
        (_, Some(&ti)) if ti == t => values.get(i).copied(),
        (Some(j), Some(&ti)) => {
            let w = (t - times[j]) / (ti - times[j]);
            Some((1.0 - w) * values[j] + w * values[i])
        }
        (Some(j), None) => values.get(j).copied(),
        (None, _) => values.first().copied(),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn interpolates_between_output_times() {
        let (t, v) = ([0.0, 1.0, 3.0], [0.0, 10.0, 30.0]);
        assert_eq!(super::at(&t, &v, 2.0), Some(20.0));
        assert_eq!(super::at(&t, &v, 1.0), Some(10.0));
        assert_eq!(super::at(&t, &v, 3.0), Some(30.0));
        assert_eq!(super::at(&t, &v, 0.0), Some(0.0));
    }
}
