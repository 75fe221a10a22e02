//! [`Spec`]: a sweep as its TOML file describes it (`twirl sweep --example` prints one, every
//! field documented): the configuration every trial starts from, the swept fields and how
//! each takes its values, the repeats, the seed and the cap.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use sha2::{Digest, Sha256};
use toml::{Table, Value};

use super::draw::Draw;
use super::toml_path::TomlPath;
use crate::run::config::{RunConfig, toml_message};

/// The documented example spec, `twirl sweep --example`.
pub const EXAMPLE: &str = include_str!("example.toml");

/// The regrasps a trial runs to when the spec gives no cap.
pub const DEFAULT_MAX_REGRASPS: u32 = 30;

/// Fields the sweep sets itself: the cap sets the regrasps and the duration, the trial seed
/// the simulator's seed.
const SET_BY_THE_SWEEP: [(&str, &str); 3] = [
    ("run.regrasps", "sweep.max_regrasps sets it"),
    ("run.duration_s", "sweep.max_regrasps sets it"),
    ("sim.seed", "each trial's seed sets it"),
];

/// Reads a spec's base file: from its name as the spec gives it, the name to show in
/// errors and its text.
type ReadBase<'a> = dyn Fn(&Path) -> Result<(String, String), String> + 'a;

/// A spec that cannot be used: where, and what is wrong, naming the field and the value.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecError(pub String);

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SpecError {}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpecFile {
    #[serde(default)]
    sweep: SweepTable,
    #[serde(default)]
    config: Table,
    #[serde(default)]
    param: Vec<ParamTable>,
}

#[derive(Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct SweepTable {
    base: Option<PathBuf>,
    repeats: u32,
    seed: u64,
    paired: bool,
    max_regrasps: u32,
    shards: Option<u32>,
}

impl Default for SweepTable {
    fn default() -> Self {
        Self {
            base: None,
            repeats: 1,
            seed: 0,
            paired: false,
            max_regrasps: DEFAULT_MAX_REGRASPS,
            shards: None,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamTable {
    field: String,
    values: Option<Vec<Value>>,
    switch: Option<bool>,
    uniform: Option<[Value; 2]>,
    normal: Option<NormalTable>,
    #[serde(default)]
    per_finger: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct NormalTable {
    mean: f64,
    sd: f64,
    min: f64,
    max: f64,
}

/// One swept field.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// The field, by its path in the configuration file.
    pub field: TomlPath,
    /// How it takes its values.
    pub draw: Draw,
    /// Each of the three fingers' elements drawn on its own.
    pub per_finger: bool,
}

impl Param {
    /// Its columns in the trial table: the field, or each finger's element.
    pub fn columns(&self) -> Vec<String> {
        if self.per_finger {
            (0..3).map(|i| self.field.index(i).to_string()).collect()
        } else {
            vec![self.field.to_string()]
        }
    }
}

/// The base configuration file named by `sweep.base`.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseFile {
    /// As the spec names it.
    pub given: PathBuf,
    /// Its text.
    pub text: String,
}

/// A sweep, read and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    /// The spec's file, for errors.
    pub source: String,
    /// Its text.
    pub text: String,
    /// The base configuration file, if it names one.
    pub base: Option<BaseFile>,
    /// Trials at each grid point.
    pub repeats: u32,
    /// The seed every trial's seed follows from.
    pub seed: u64,
    /// Whether every grid point's `r`-th repeat takes the same seed (and so the same
    /// random draws and `sim.seed`), making the points' trials pairs of one another;
    /// otherwise every trial has its own.
    pub paired: bool,
    /// The regrasps a trial runs to at most.
    pub max_regrasps: u32,
    /// The shards of an indexed batch job, if the spec says.
    pub shards: Option<u32>,
    /// The configuration every trial starts from, as a partial TOML tree (the base file,
    /// then `[config]`); what it leaves out takes its default.
    pub config: Table,
    /// The swept fields, in the spec's order.
    pub params: Vec<Param>,
}

impl Spec {
    /// Reads the spec at `path`; its `sweep.base` is relative to the spec's directory.
    pub fn read(path: &Path) -> Result<Self, SpecError> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| SpecError(format!("cannot read {source}: {e}")))?;
        let dir = path.parent().unwrap_or(Path::new(""));
        Self::parse(&text, &source, dir)
    }

    /// Parses spec `text` from `source`, a base file being read relative to `dir`.
    pub fn parse(text: &str, source: &str, dir: &Path) -> Result<Self, SpecError> {
        Self::parse_with(text, source, &|given| {
            let path = dir.join(given);
            let text = std::fs::read_to_string(&path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            Ok((path.display().to_string(), text))
        })
    }

    /// The spec a results directory's sidecar holds, with the base file's text it kept.
    pub fn from_sidecar(sidecar: &super::sidecar::Sidecar) -> Result<Self, SpecError> {
        Self::parse_with(&sidecar.spec, &sidecar.spec_file, &|given| {
            let text = sidecar
                .base
                .clone()
                .ok_or("the sidecar holds no base file")?;
            Ok((given.display().to_string(), text))
        })
    }

    /// Parses `text`, `read_base` giving a base file's name for errors and its text.
    fn parse_with(text: &str, source: &str, read_base: &ReadBase<'_>) -> Result<Self, SpecError> {
        let error = |message: String| SpecError(format!("{source}: {message}"));
        let file: SpecFile = toml::from_str(text).map_err(|e| error(toml_message(&e, text)))?;
        let sweep = file.sweep;
        for (field, value) in [
            ("sweep.repeats", sweep.repeats),
            ("sweep.max_regrasps", sweep.max_regrasps),
            ("sweep.shards", sweep.shards.unwrap_or(1)),
        ] {
            if value == 0 {
                return Err(error(format!("{field} = 0: must be >= 1")));
            }
        }
        let (base, mut config) = match &sweep.base {
            Some(given) => {
                let (shown, text) = read_base(given)
                    .map_err(|e| error(format!("sweep.base = {}: {e}", given.display())))?;
                RunConfig::from_toml(&text, &shown).map_err(|e| SpecError(e.to_string()))?;
                let tree: Table = toml::from_str(&text)
                    .map_err(|e| SpecError(format!("{shown}: {}", toml_message(&e, &text))))?;
                let base = BaseFile {
                    given: given.clone(),
                    text,
                };
                (Some(base), tree)
            }
            None => (None, Table::new()),
        };
        // The cap and the trial seed would overwrite these without a word.
        for (field, why) in SET_BY_THE_SWEEP
            .iter()
            .filter(|(f, _)| *f != "run.duration_s")
        {
            if let Some(value) = TomlPath::parse(field)
                .ok()
                .and_then(|path| path.get(&file.config).cloned())
            {
                return Err(error(format!(
                    "[config]: {field} = {value}: {why}, not [config]"
                )));
            }
        }
        merge(&mut config, file.config);
        Value::Table(config.clone())
            .try_into::<RunConfig>()
            .map_err(|e| error(format!("[config]: {}", e.message().replace('\n', " "))))?
            .validate()
            .map_err(|e| error(format!("[config]: {e}")))?;
        let mut params: Vec<Param> = Vec::new();
        for (i, table) in file.param.into_iter().enumerate() {
            let name = format!("param {} ({})", i + 1, table.field);
            let param = param(table).map_err(|e| error(format!("{name}: {e}")))?;
            if let Some(twin) = params.iter().find(|p| p.field == param.field) {
                return Err(error(format!("{name}: {} is swept twice", twin.field)));
            }
            params.push(param);
        }
        Ok(Self {
            source: source.to_owned(),
            text: text.to_owned(),
            base,
            repeats: sweep.repeats,
            seed: sweep.seed,
            paired: sweep.paired,
            max_regrasps: sweep.max_regrasps,
            shards: sweep.shards,
            config,
            params,
        })
    }

    /// SHA-256 of the spec's text and its base file's, in hex: what a results directory
    /// is checked against.
    pub fn hash(&self) -> String {
        let mut hash = Sha256::new();
        hash.update(self.text.as_bytes());
        if let Some(base) = &self.base {
            hash.update([0]);
            hash.update(base.text.as_bytes());
        }
        hash.finalize().iter().map(|b| format!("{b:02x}")).collect()
    }

    /// The swept columns of the trial table, in the spec's order.
    pub fn columns(&self) -> Vec<String> {
        self.params.iter().flat_map(Param::columns).collect()
    }
}

/// Merges `over` into `tree` as a second file would: tables field by field, other values
/// replaced. A table that names its `kind` replaces the table it lands on whole, since
/// its fields are that kind's.
pub fn merge(tree: &mut Table, over: Table) {
    for (key, value) in over {
        match (tree.get_mut(&key), value) {
            (Some(Value::Table(into)), Value::Table(from)) if !from.contains_key("kind") => {
                merge(into, from)
            }
            (_, value) => {
                tree.insert(key, value);
            }
        }
    }
}

fn param(table: ParamTable) -> Result<Param, String> {
    let field = TomlPath::parse(&table.field)?;
    if let Some((_, why)) = SET_BY_THE_SWEEP
        .iter()
        .find(|(f, _)| TomlPath::parse(f).is_ok_and(|f| f == field))
    {
        return Err(format!("{field} cannot be swept: {why}"));
    }
    let given = [
        table.values.is_some(),
        table.switch.is_some(),
        table.uniform.is_some(),
        table.normal.is_some(),
    ];
    if given.iter().filter(|g| **g).count() != 1 {
        return Err("give exactly one of values, switch, uniform or normal".into());
    }
    let draw = if let Some(values) = table.values {
        Draw::Values(values)
    } else if let Some(switch) = table.switch {
        if !switch {
            return Err("switch = false: say switch = true to sweep the table off and on".into());
        }
        let default = Value::try_from(RunConfig::default()).map_err(|e| e.to_string())?;
        if let Some(table) = default.as_table()
            && field.get(table).is_some()
        {
            return Err(format!(
                "switch = true: {field} is in the default configuration, so it cannot be \
                 switched off (a switch is for an optional table, such as sim.hand.tendons)"
            ));
        }
        Draw::Switch
    } else if let Some([low, high]) = table.uniform {
        match (&low, &high) {
            (Value::Integer(low), Value::Integer(high)) => Draw::UniformInteger {
                low: *low,
                high: *high,
            },
            _ => {
                let number = |v: &Value| match v {
                    Value::Float(x) => Some(*x),
                    Value::Integer(n) => Some(*n as f64),
                    _ => None,
                };
                match (number(&low), number(&high)) {
                    (Some(low), Some(high)) => Draw::Uniform { low, high },
                    _ => return Err(format!("uniform = [{low}, {high}]: give two numbers")),
                }
            }
        }
    } else if let Some(n) = table.normal {
        Draw::Normal {
            mean: n.mean,
            sd: n.sd,
            min: n.min,
            max: n.max,
        }
    } else {
        return Err("give exactly one of values, switch, uniform or normal".into());
    };
    draw.check()?;
    if table.per_finger && draw.grid().is_some() {
        return Err(
            "per_finger = true: only a random draw (uniform or normal) is drawn per finger".into(),
        );
    }
    Ok(Param {
        field,
        draw,
        per_finger: table.per_finger,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Spec, String> {
        Spec::parse(text, "s.toml", Path::new(".")).map_err(|e| e.0)
    }

    #[test]
    fn the_example_parses() {
        let spec = parse(EXAMPLE).unwrap();
        assert!(spec.params.len() >= 3);
        assert!(spec.columns().contains(&"sim.hand.friction[2]".to_owned()));
    }

    #[test]
    fn bad_specs_name_the_file_the_field_and_the_value() {
        for (text, says) in [
            (
                "[sweep]\nrepeats = 0\n",
                "s.toml: sweep.repeats = 0: must be >= 1",
            ),
            (
                "[[param]]\nfield = \"sim.hand.friction\"\nuniform = [0.7, 0.3]\n",
                "s.toml: param 1 (sim.hand.friction): uniform = [0.7, 0.3]: an empty range",
            ),
            (
                "[[param]]\nfield = \"sim.seed\"\nvalues = [1, 2]\n",
                "s.toml: param 1 (sim.seed): sim.seed cannot be swept",
            ),
            (
                "[[param]]\nfield = \"sim.hand\"\nswitch = true\n",
                "sim.hand is in the default configuration",
            ),
            (
                "[[param]]\nfield = \"a..b\"\nvalues = [1]\n",
                "s.toml: param 1 (a..b): `a..b` is not a field path",
            ),
            (
                "[[param]]\nfield = \"sim.bar.mass_kg\"\nvalues = [1]\nuniform = [0, 1]\n",
                "give exactly one of",
            ),
            (
                "[[param]]\nfield = \"sim.bar.mass_kg\"\nvalues = [0.1]\nper_finger = true\n",
                "only a random draw",
            ),
            (
                "[config.sim.bar]\nmass_kg = -1.0\n",
                "s.toml: [config]: sim.bar.mass_kg = -1",
            ),
            (
                "[config.sim.bar]\nmas_kg = 1.0\n",
                "s.toml: [config]: unknown field `mas_kg`",
            ),
            (
                "[sweep]\nrepeat = 2\n",
                "s.toml: line 2: unknown field `repeat`",
            ),
            (
                "[config.run]\nregrasps = 6\n",
                "s.toml: [config]: run.regrasps = 6: sweep.max_regrasps sets it, not [config]",
            ),
            (
                "[config.sim]\nseed = 3\n",
                "s.toml: [config]: sim.seed = 3: each trial's seed sets it, not [config]",
            ),
            (
                "[sweep]\nbase = \"no/such.toml\"\n",
                "sweep.base = no/such.toml: cannot read",
            ),
        ] {
            let e = parse(text).unwrap_err();
            assert!(e.contains(says), "{text}: {e}");
            assert!(!e.contains('\n'), "{e}");
        }
    }

    #[test]
    fn the_hash_follows_the_text() {
        let a = parse("[sweep]\nrepeats = 2\n").unwrap();
        let b = parse("[sweep]\nrepeats = 3\n").unwrap();
        assert_eq!(a.hash().len(), 64);
        assert_eq!(a.hash(), parse("[sweep]\nrepeats = 2\n").unwrap().hash());
        assert_ne!(a.hash(), b.hash());
    }

    #[test]
    fn config_merges_field_by_field_and_a_kind_replaces() {
        let mut tree: Table = toml::from_str(
            "[sim.hand]\nfriction = [0.4, 0.5, 0.6]\n[sim.bar.shape]\nkind = \"hexagon\"\nacross_flats_m = 0.05\n",
        )
        .unwrap();
        let over: Table = toml::from_str(
            "[sim.hand]\nfingertip_radius_m = 0.004\n[sim.bar.shape]\nkind = \"triangle\"\nside_m = 0.07\n",
        )
        .unwrap();
        merge(&mut tree, over);
        let config: RunConfig = Value::Table(tree).try_into().unwrap();
        assert_eq!(config.sim.hand.friction, [0.4, 0.5, 0.6]);
        assert_eq!(config.sim.hand.fingertip_radius_m, 0.004);
        assert_eq!(
            config.sim.bar.shape,
            twirl_sim::BarShape::Triangle { side_m: 0.07 }
        );
    }
}
