//! [`plan`]: every trial of a spec drawn and checked before the first one runs.
//!
//! The grid is the product of the `values` and `switch` fields (the first field varying
//! slowest), each point run `repeats` times: trial `id = point * repeats + repeat`. Trial
//! `id`'s seed is the `id`-th number of the SplitMix64 stream of the spec's seed (with
//! `sweep.paired`, the `repeat`-th: every point's `r`-th trial the same seed), so a trial
//! is the same whichever shard, machine or order runs it. The seed sets the trial's
//! random draws (Xoshiro256++, in the spec's order of fields) and its `sim.seed`.

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rayon::prelude::*;
use toml::{Table, Value};
use twirl_sim::rng::SplitMix64;

use super::draw::{Draw, cell};
use super::spec::{Param, Spec, SpecError};
use crate::run::Run;
use crate::run::config::{RunConfig, RunSettings};

/// One trial: a full `twirl sim` run.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Its place in the sweep, from 0.
    pub id: u64,
    /// Its seed.
    pub seed: u64,
    /// Its value of each swept column, as the trial table writes it.
    pub values: Vec<String>,
    /// What it runs.
    pub config: RunConfig,
    /// Why the simulator refuses to build this trial's scene, when it refuses it for this
    /// trial's seed only (its random fingertip placement put two fingertips into each
    /// other, say): the trial is recorded as failed at the start, not run.
    pub refused: Option<String>,
}

/// A spec's trials.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The swept columns, in the spec's order.
    pub columns: Vec<String>,
    /// Every trial, by id.
    pub trials: Vec<Trial>,
}

/// Trial `id`'s seed: the `id`-th number (from 0) of the SplitMix64 stream of `seed`.
pub fn trial_seed(seed: u64, id: u64) -> u64 {
    // SplitMix64 adds its constant before each output, so the stream from
    // seed + id * constant starts at the id-th number of the stream from seed.
    SplitMix64::new(seed.wrapping_add(id.wrapping_mul(0x9E37_79B9_7F4A_7C15))).next_u64()
}

/// The simulated duration a trial with `regrasps` as its cap may take, s: the default
/// run's time per regrasp, or the base configuration's duration if longer.
pub fn capped_duration_s(regrasps: u32, base_duration_s: f64) -> f64 {
    let defaults = RunSettings::default();
    let per_regrasp = defaults.duration_s / f64::from(defaults.regrasps);
    base_duration_s.max(per_regrasp * f64::from(regrasps))
}

/// Other seeds a refused trial is tried with: if the simulator takes any of them, the
/// refusal came from the trial's random draw, not from a value of the spec. Placement
/// noise of 1-3 mm refuses up to 3 draws in 8 (two fingertips 11 mm apart overlap:
/// README, "Robustness"), and with 4 other seeds a 128-trial sweep of it stopped on a
/// false bad spec (examples/robustness/approach.toml); with 16 a trial is mistaken about
/// once in 10^7 (each try is a scene build, milliseconds).
const OTHER_SEEDS: u64 = 16;

/// Draws and checks every trial of `spec`: each configuration is read into the real
/// configuration types, checked, and built into a scene and a gait, as `twirl sim` does
/// before its first step. The first trial that fails names the spec, the trial, the
/// field and the value; a trial the simulator refuses with its own seed but takes with
/// another is kept, marked [`Trial::refused`].
pub fn plan(spec: &Spec) -> Result<Plan, SpecError> {
    let reference =
        full_tree(&spec.config).map_err(|e| SpecError(format!("{}: {e}", spec.source)))?;
    let axes: Vec<Vec<Value>> = spec.params.iter().filter_map(|p| p.draw.grid()).collect();
    let points: usize = axes.iter().map(Vec::len).product();
    let count = points as u64 * u64::from(spec.repeats);
    let trials: Vec<Trial> = (0..count)
        .into_par_iter()
        .map(|id| trial(spec, &reference, &axes, id))
        .collect::<Result<_, _>>()?;
    Ok(Plan {
        columns: spec.columns(),
        trials,
    })
}

/// The whole configuration of a partial tree, as a tree: where a swept array's other
/// elements come from.
fn full_tree(partial: &Table) -> Result<Table, String> {
    let config: RunConfig = Value::Table(partial.clone())
        .try_into()
        .map_err(|e: toml::de::Error| e.message().to_owned())?;
    match Value::try_from(config).map_err(|e| e.to_string())? {
        Value::Table(t) => Ok(t),
        _ => Err("the configuration is not a table".into()),
    }
}

/// The value each param takes in trial `id`: one value, or three for a per-finger draw.
fn draws(spec: &Spec, axes: &[Vec<Value>], id: u64, seed: u64) -> Vec<Vec<Value>> {
    let mut point = (id / u64::from(spec.repeats)) as usize;
    // The grid index of each axis, the last axis varying fastest.
    let mut index = vec![0; axes.len()];
    for (i, axis) in axes.iter().enumerate().rev() {
        index[i] = point % axis.len();
        point /= axis.len();
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut axis = 0;
    spec.params
        .iter()
        .map(|p| match p.draw.grid() {
            Some(values) => {
                let v = values[index[axis]].clone();
                axis += 1;
                vec![v]
            }
            None => {
                let n = if p.per_finger { 3 } else { 1 };
                (0..n).filter_map(|_| p.draw.sample(&mut rng)).collect()
            }
        })
        .collect()
}

/// Applies `params`' values to the partial tree `tree`: switches last, so a switch that is
/// off wins over a field set inside its table.
fn apply(tree: &mut Table, reference: &Table, params: &[(&Param, &[Value])]) -> Result<(), String> {
    let (switches, fields): (Vec<_>, Vec<_>) =
        params.iter().partition(|(p, _)| p.draw == Draw::Switch);
    for (param, values) in fields.iter().chain(&switches) {
        let field = &param.field;
        match (&param.draw, *values) {
            (Draw::Switch, [Value::Boolean(true)]) => {
                if field.get(tree).is_none() {
                    field.set(tree, reference, Value::Table(Table::new()))?;
                }
            }
            (Draw::Switch, _) => field.remove(tree)?,
            (_, [value]) if !param.per_finger => field.set(tree, reference, value.clone())?,
            (_, per_finger) => {
                for (i, value) in per_finger.iter().enumerate() {
                    field.index(i).set(tree, reference, value.clone())?;
                }
            }
        }
    }
    Ok(())
}

/// The configuration of `tree` with the cap and the seed set, read and checked; then
/// whether the simulator builds it, as `twirl sim` would before its first step.
fn configure(
    spec: &Spec,
    tree: Table,
    seed: u64,
) -> Result<(RunConfig, Result<(), String>), String> {
    let mut config: RunConfig = Value::Table(tree)
        .try_into()
        .map_err(|e: toml::de::Error| e.message().replace('\n', " "))?;
    config.run.regrasps = spec.max_regrasps;
    config.run.duration_s = capped_duration_s(spec.max_regrasps, config.run.duration_s);
    config.sim.seed = seed;
    config.validate()?;
    let builds = Run::new(&config).map(drop).map_err(|e| e.to_string());
    Ok((config, builds))
}

/// Whether the simulator builds `config` with some other seed.
fn builds_with_another_seed(config: &RunConfig, seed: u64) -> bool {
    (1..=OTHER_SEEDS).any(|k| {
        let mut other = config.clone();
        other.sim.seed = trial_seed(seed, k);
        Run::new(&other).is_ok()
    })
}

fn trial(spec: &Spec, reference: &Table, axes: &[Vec<Value>], id: u64) -> Result<Trial, SpecError> {
    let stream_index = if spec.paired {
        id % u64::from(spec.repeats)
    } else {
        id
    };
    let seed = trial_seed(spec.seed, stream_index);
    let values = draws(spec, axes, id, seed);
    let pairs: Vec<(&Param, &[Value])> = spec
        .params
        .iter()
        .zip(&values)
        .map(|(p, v)| (p, v.as_slice()))
        .collect();
    let fails_alone = |pair: &(&Param, &[Value])| {
        let mut alone = spec.config.clone();
        match apply(&mut alone, reference, std::slice::from_ref(pair))
            .and_then(|()| configure(spec, alone, seed))
        {
            Err(_) => true,
            Ok((config, Err(_))) => !builds_with_another_seed(&config, seed),
            Ok((_, Ok(()))) => false,
        }
    };
    let refuse = |e: String| {
        // Name the field that fails on its own, if one does.
        let what = match pairs.iter().find(|pair| fails_alone(pair)) {
            Some((param, values)) => describe(param, values),
            None => pairs
                .iter()
                .map(|(p, v)| describe(p, v))
                .collect::<Vec<_>>()
                .join(", "),
        };
        SpecError(format!("{}: trial {id} ({what}): {e}", spec.source))
    };
    let mut tree = spec.config.clone();
    let (config, builds) = apply(&mut tree, reference, &pairs)
        .and_then(|()| configure(spec, tree, seed))
        .map_err(refuse)?;
    let refused = match builds {
        Ok(()) => None,
        Err(why) if builds_with_another_seed(&config, seed) => Some(why),
        Err(why) => return Err(refuse(why)),
    };
    Ok(Trial {
        id,
        seed,
        values: values.iter().flatten().map(cell).collect(),
        config,
        refused,
    })
}

fn describe(param: &Param, values: &[Value]) -> String {
    match values {
        [one] => format!("{} = {one}", param.field),
        many => {
            let all: Vec<String> = many.iter().map(ToString::to_string).collect();
            format!("{} = [{}]", param.field, all.join(", "))
        }
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    fn spec(text: &str) -> Spec {
        Spec::parse(text, "s.toml", Path::new(".")).unwrap()
    }

    #[test]
    fn trial_seeds_are_the_stream_of_the_sweep_seed() {
        let mut stream = SplitMix64::new(42);
        for id in 0..5 {
            assert_eq!(trial_seed(42, id), stream.next_u64());
        }
    }

    #[test]
    fn the_grid_is_the_product_and_each_trial_gets_its_values() {
        let s = spec(
            "[sweep]\nrepeats = 2\nmax_regrasps = 2\n\
             [[param]]\nfield = \"sim.hand.placement_noise_m\"\nvalues = [0.0, 0.0001]\n\
             [[param]]\nfield = \"sim.hand.friction\"\nuniform = [0.3, 0.7]\nper_finger = true\n\
             [[param]]\nfield = \"sim.hand.tendons\"\nswitch = true\n",
        );
        let p = plan(&s).unwrap();
        assert_eq!(p.trials.len(), 2 * 2 * 2);
        assert_eq!(
            p.columns,
            [
                "sim.hand.placement_noise_m",
                "sim.hand.friction[0]",
                "sim.hand.friction[1]",
                "sim.hand.friction[2]",
                "sim.hand.tendons"
            ]
        );
        for t in &p.trials {
            let c = &t.config;
            // The first field varies slowest, then the switch, then the repeats.
            let noise = if t.id < 4 { 0.0 } else { 0.0001 };
            assert_eq!(c.sim.hand.placement_noise_m, noise, "{t:?}");
            assert_eq!(c.sim.hand.tendons.is_some(), (t.id / 2) % 2 == 1);
            assert_eq!(t.values[4], c.sim.hand.tendons.is_some().to_string());
            for (i, mu) in c.sim.hand.friction.iter().enumerate() {
                assert!((0.3..0.7).contains(mu));
                assert_eq!(t.values[1 + i].parse::<f64>().unwrap() as f32, *mu);
            }
            assert_ne!(c.sim.hand.friction[0], c.sim.hand.friction[1]);
            assert_eq!(c.sim.seed, t.seed);
            assert_eq!(c.run.regrasps, 2);
            assert_eq!(c.run.duration_s, 30.0);
            assert_eq!(t.refused, None);
        }
        // Drawn again, the same trials.
        assert_eq!(plan(&s).unwrap(), p);
    }

    #[test]
    fn paired_trials_share_their_seed_and_draws_across_the_grid() {
        let text = |paired: bool| {
            format!(
                "[sweep]\nrepeats = 3\nseed = 9\nmax_regrasps = 2\npaired = {paired}\n\
                 [[param]]\nfield = \"sim.hand.placement_noise_m\"\nvalues = [0.0, 0.0001]\n\
                 [[param]]\nfield = \"sim.hand.friction[1]\"\nuniform = [0.3, 0.7]\n"
            )
        };
        let paired = plan(&spec(&text(true))).unwrap();
        assert_eq!(paired.trials.len(), 6);
        for t in &paired.trials {
            // The r-th repeat of every grid point: trial r of the stream.
            let twin = &paired.trials[(t.id as usize + 3) % 6];
            assert_eq!(t.seed, trial_seed(9, t.id % 3), "{t:?}");
            assert_eq!(t.seed, twin.seed);
            assert_eq!(t.config.sim.seed, twin.config.sim.seed);
            assert_eq!(t.values[1], twin.values[1], "the same draw");
            assert_ne!(t.values[0], twin.values[0], "at another grid point");
        }
        let repeats: Vec<u64> = paired.trials[..3].iter().map(|t| t.seed).collect();
        assert!(repeats[0] != repeats[1] && repeats[1] != repeats[2]);
        // Unpaired, every trial has its own.
        let own = plan(&spec(&text(false))).unwrap();
        for t in &own.trials {
            assert_eq!(t.seed, trial_seed(9, t.id));
        }
    }

    #[test]
    fn a_seed_the_simulator_refuses_is_a_refused_trial_a_value_is_a_bad_spec() {
        // 3 mm of placement noise puts fingertips 1 and 2 into each other for some seeds.
        let s = spec("[sweep]\nrepeats = 12\n[config.sim.hand]\nplacement_noise_m = 0.003\n");
        let p = plan(&s).unwrap();
        let refused: Vec<&Trial> = p.trials.iter().filter(|t| t.refused.is_some()).collect();
        assert!(
            !refused.is_empty() && refused.len() < 12,
            "{}",
            refused.len()
        );
        assert!(
            refused[0]
                .refused
                .as_ref()
                .unwrap()
                .contains("would overlap")
        );
        // Fingertips 1 and 2 overlapping for every seed: the spacing is the spec's fault.
        // (The spacing is the sweep gait's first grasp; the paper gait places its pattern.)
        let s = spec(
            "[config.gait]\nkind = \"sweep\"\n\
             [[param]]\nfield = \"sim.hand.finger_spacing_m\"\nvalues = [0.012, 0.004]\n",
        );
        let e = plan(&s).unwrap_err().0;
        assert!(
            e.starts_with("s.toml: trial 1 (sim.hand.finger_spacing_m = 0.004): "),
            "{e}"
        );
    }

    #[test]
    fn the_cap_raises_the_duration() {
        let s = spec("[sweep]\nmax_regrasps = 30\n");
        let p = plan(&s).unwrap();
        assert_eq!(p.trials.len(), 1);
        assert_eq!(p.trials[0].config.run.regrasps, 30);
        assert_eq!(p.trials[0].config.run.duration_s, 75.0);
    }

    #[test]
    fn a_value_the_simulator_refuses_names_the_trial_field_and_value() {
        let s = spec(
            "[[param]]\nfield = \"sim.hand.friction[1]\"\nvalues = [0.5, -0.2]\n\
             [[param]]\nfield = \"sim.bar.mass_kg\"\nvalues = [0.05]\n",
        );
        let e = plan(&s).unwrap_err().0;
        assert!(
            e.starts_with(
                "s.toml: trial 1 (sim.hand.friction[1] = -0.2): sim.hand.friction[1] = -0.2"
            ),
            "{e}"
        );
        let s = spec("[[param]]\nfield = \"sim.hand.fingertip_radius_m\"\nvalues = [\"big\"]\n");
        let e = plan(&s).unwrap_err().0;
        assert!(
            e.starts_with("s.toml: trial 0 (sim.hand.fingertip_radius_m = \"big\"): "),
            "{e}"
        );
        let s = spec("[[param]]\nfield = \"sim.hand.fingertip_radius\"\nvalues = [0.004]\n");
        let e = plan(&s).unwrap_err().0;
        assert!(e.contains("unknown field `fingertip_radius`"), "{e}");
        let s = spec("[[param]]\nfield = \"sim.hand.friction[5]\"\nvalues = [0.4]\n");
        let e = plan(&s).unwrap_err().0;
        assert!(
            e.contains("sim.hand.friction has 3 elements, so there is no [5]"),
            "{e}"
        );
    }
}
