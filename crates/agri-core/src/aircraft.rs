//! Aircraft profiles: every vehicle option of an airframe in one TOML file, its keys the
//! options' names with underscores (`turn_radius = 2.0` for `--turn-radius 2`). The CLI
//! (`--aircraft`), Python (`aircraft=`) and the C API (`"aircraft"`) read profiles here, so one
//! profile means the same options everywhere; each front end fills in the options the caller did
//! not give, so options given explicitly win over the profile.
//!
//! A profile is found ([`find`]) as a file (a name with a `/` or ending in `.toml`), then in the
//! user's folder ([`user_dir`]: `$XDG_CONFIG_HOME/agri/aircraft/NAME.toml`, else
//! `~/.config/agri/aircraft/`), then among the [`BUILT_IN`] ones (`crates/agri-core/aircraft/`).
//! The library does no file I/O: the caller passes the function that reads a file.

use crate::config::{option_spec, OptionSpec, OptionValue};
use crate::mission::options::mission_option_spec;
use crate::AgriError;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

/// The built-in profiles: name and TOML text (with its sources in the comments).
pub const BUILT_IN: &[(&str, &str)] = &[
    ("small-multirotor", include_str!("../aircraft/small-multirotor.toml")),
    ("large-multirotor", include_str!("../aircraft/large-multirotor.toml")),
    ("helicopter", include_str!("../aircraft/helicopter.toml")),
];

/// A profile found: where it came from (a file, or `built-in NAME`) and its text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Profile {
    /// The file, or `built-in NAME`.
    pub source: String,
    /// The TOML text.
    pub text: String,
}

/// A profile's value of one option, of the option's kind.
#[derive(Debug, Clone, PartialEq)]
pub enum ProfileValue {
    /// A number (for an option that takes a number; an integer in the file is read as one).
    Number(f64),
    /// A whole number 0 or more (for an option that takes one).
    Integer(u64),
    /// One of the option's words.
    Word(String),
}

impl std::fmt::Display for ProfileValue {
    /// As the command line spells it.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ProfileValue::Number(x) => write!(f, "{x}"),
            ProfileValue::Integer(n) => write!(f, "{n}"),
            ProfileValue::Word(w) => f.write_str(w),
        }
    }
}

/// One option of a profile: the option (a plan or a mission option) and its value.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileOption {
    /// The option (its `name` is the CLI's flag without the dashes).
    pub spec: &'static OptionSpec,
    /// The value.
    pub value: ProfileValue,
}

impl ProfileOption {
    /// The option's keyword in Python and in the C API's options (`turn_radius`).
    pub fn keyword(&self) -> String {
        self.spec.python.map_or_else(|| self.spec.name.replace('-', "_"), str::to_string)
    }
}

/// The built-in profile `name`.
pub fn built_in(name: &str) -> Option<Profile> {
    BUILT_IN
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, text)| Profile { source: format!("built-in {n}"), text: (*text).to_string() })
}

/// The user's profile folder from the values of `XDG_CONFIG_HOME` and `HOME`:
/// `$XDG_CONFIG_HOME/agri/aircraft`, else `$HOME/.config/agri/aircraft` (empty values unset).
pub fn user_dir(xdg_config_home: Option<&OsStr>, home: Option<&OsStr>) -> Option<PathBuf> {
    let base = match xdg_config_home.filter(|v| !v.is_empty()) {
        Some(x) => PathBuf::from(x),
        None => PathBuf::from(home.filter(|v| !v.is_empty())?).join(".config"),
    };
    Some(base.join("agri").join("aircraft"))
}

/// The user's profile folder of this process's environment ([`user_dir`] of `XDG_CONFIG_HOME`
/// and `HOME`).
pub fn env_user_dir() -> Option<PathBuf> {
    user_dir(std::env::var_os("XDG_CONFIG_HOME").as_deref(), std::env::var_os("HOME").as_deref())
}

/// Whether `name` names a profile file rather than a profile by name.
pub fn is_file_name(name: &str) -> bool {
    name.contains('/') || name.contains(std::path::MAIN_SEPARATOR) || name.ends_with(".toml")
}

/// Finds the profile `name`: a file, a profile of the user's folder `user_dir`, or a built-in
/// one. `read` reads a file (`std::fs::read_to_string`); a file it does not find
/// ([`std::io::ErrorKind::NotFound`]) is looked for further.
pub fn find(
    name: &str,
    user_dir: Option<&Path>,
    read: &dyn Fn(&Path) -> std::io::Result<String>,
) -> Result<Profile, AgriError> {
    let read_profile = |p: &Path| match read(p) {
        Ok(text) => Ok(Some(Profile { source: p.display().to_string(), text })),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(AgriError::option("aircraft", format!("profile {}: cannot read it: {e}", p.display()))),
    };
    if is_file_name(name) {
        return read_profile(Path::new(name))?
            .ok_or_else(|| AgriError::option("aircraft", format!("profile {name}: cannot read it: no such file")));
    }
    if let Some(p) = user_dir.map(|d| d.join(format!("{name}.toml"))) {
        if let Some(found) = read_profile(&p)? {
            return Ok(found);
        }
    }
    built_in(name).ok_or_else(|| {
        AgriError::option(
            "aircraft",
            format!(
                "{name}: no such profile (built-in: {}; or a FILE.toml, or {name}.toml in {})",
                BUILT_IN.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", "),
                user_dir.map_or("~/.config/agri/aircraft".to_string(), |d| d.display().to_string())
            ),
        )
    })
}

/// The options of `profile`, in the order of their keys, each checked: a known option (plan or
/// mission), a value of the option's kind (a number, a whole number, one of its words). An error
/// names the profile (its file) and the key.
pub fn parse(profile: &Profile) -> Result<Vec<ProfileOption>, AgriError> {
    let src = &profile.source;
    let table: toml::Table = (profile.text.parse()).map_err(|e: toml::de::Error| {
        AgriError::option("aircraft", format!("profile {src}: not TOML: {}", e.message()))
    })?;
    let mut out = Vec::with_capacity(table.len());
    for (key, value) in &table {
        let bad = |what: String| AgriError::option("aircraft", format!("profile {src}: key {key}: {what}"));
        let spec: &'static OptionSpec =
            match option_spec(&key.replace('_', "-")).or_else(|| mission_option_spec(&key.replace('_', "-"))) {
                Some(s) if s.cli => s,
                _ => {
                    return Err(bad(
                        "not an option (keys are the options' names with underscores, e.g. turn_radius)".into()
                    ))
                }
            };
        let value = match (spec.default, value) {
            (_, toml::Value::Float(f)) if !f.is_finite() => {
                return Err(bad(format!("must be a finite number, got {f}")))
            }
            (OptionValue::Float(_), toml::Value::Float(f)) => ProfileValue::Number(*f),
            // Integers within 2^53 are exact as f64, as the command line would read them.
            (OptionValue::Float(_), toml::Value::Integer(i)) => ProfileValue::Number(*i as f64),
            (OptionValue::Float(_), other) => return Err(bad(format!("must be a number, got {}", shown(other)))),
            (OptionValue::Int(_), toml::Value::Integer(i)) if *i >= 0 => ProfileValue::Integer(*i as u64),
            (OptionValue::Int(_), other) => {
                return Err(bad(format!("must be a whole number 0 or more, got {}", shown(other))))
            }
            (_, toml::Value::String(s)) => ProfileValue::Word(s.clone()),
            // An option with no default (tank_l, max_items, ...): the number as written.
            (_, toml::Value::Integer(i)) if *i >= 0 => ProfileValue::Integer(*i as u64),
            (_, toml::Value::Integer(i)) => ProfileValue::Number(*i as f64),
            (_, toml::Value::Float(f)) => ProfileValue::Number(*f),
            (_, other) => return Err(bad(format!("must be a number or a word, got {}", other.type_str()))),
        };
        if let ProfileValue::Word(w) = &value {
            if !spec.choices.is_empty() && !spec.choices.contains(&w.as_str()) {
                return Err(bad(format!("must be one of {}, got {w:?}", spec.choices.join(", "))));
            }
        }
        out.push(ProfileOption { spec, value });
    }
    Ok(out)
}

/// A TOML value as a message shows it: strings quoted, other kinds by their type.
fn shown(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("{s:?}"),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => f.to_string(),
        other => other.type_str().to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_profiles_are_valid() {
        for (name, text) in BUILT_IN {
            let o = parse(&built_in(name).unwrap()).unwrap_or_else(|e| panic!("{e}"));
            assert!(o.iter().any(|p| p.spec.name == "width"), "{name}");
            assert!(text.lines().next().is_some_and(|l| l.starts_with('#')), "{name}: its source in a comment");
        }
    }

    #[test]
    fn bad_profiles_name_the_key_and_the_file() {
        let check = |text: &str, needle: &str| {
            let p = Profile { source: "my.toml".into(), text: text.into() };
            let e = parse(&p).unwrap_err().to_string();
            assert!(e.contains("my.toml") && e.contains(needle), "{e}");
        };
        check("wdth = 5", "key wdth: not an option");
        check("width = \"wide\"", "key width: must be a number");
        check("headland = 1.5", "key headland: must be a whole number");
        check("headland = -1", "key headland: must be a whole number");
        check("algo = \"spiral\"", "must be one of boustrophedon, grid");
        check("sprayer = \"hose\"", "key sprayer");
        check("width = [1, 2]", "got array");
        check("width = nan", "must be a finite number");
        check("width = 5\nwidth = 6", "not TOML");
    }

    #[test]
    fn values_keep_the_options_kind_and_keyword() {
        let p = Profile {
            source: "t".into(),
            text: "width = 11\nheadland = 2\ntank_l = 40.5\nvehicle_type = \"octo\"".into(),
        };
        let o = parse(&p).unwrap();
        let get = |n: &str| o.iter().find(|x| x.spec.name == n).unwrap();
        assert_eq!(get("width").value, ProfileValue::Number(11.0));
        assert_eq!(get("width").value.to_string(), "11");
        assert_eq!(get("headland").value, ProfileValue::Integer(2));
        assert_eq!(get("tank-l").keyword(), "tank_l");
        assert_eq!(get("tank-l").value, ProfileValue::Number(40.5));
        assert_eq!(get("vehicle-type").keyword(), "vehicle_type");
        assert_eq!(get("vehicle-type").value.to_string(), "octo");
    }

    #[test]
    fn lookup_order_is_file_then_user_folder_then_built_in() {
        let dir = Path::new("/u");
        let read = |p: &Path| -> std::io::Result<String> {
            match p.to_str() {
                Some("/u/helicopter.toml") => Ok("width = 1".into()),
                Some("my/own.toml") => Ok("width = 2".into()),
                _ => Err(std::io::ErrorKind::NotFound.into()),
            }
        };
        assert_eq!(find("helicopter", Some(dir), &read).unwrap().text, "width = 1");
        assert_eq!(find("helicopter", None, &read).unwrap().source, "built-in helicopter");
        assert_eq!(find("my/own.toml", Some(dir), &read).unwrap().text, "width = 2");
        let e = find("gone.toml", Some(dir), &read).unwrap_err().to_string();
        assert!(e.contains("gone.toml") && e.contains("no such file"), "{e}");
        let e = find("zeppelin", Some(dir), &read).unwrap_err().to_string();
        assert!(e.contains("no such profile") && e.contains("small-multirotor") && e.contains("/u"), "{e}");
        let e = find("x.toml", None, &|_| Err(std::io::Error::other("denied"))).unwrap_err().to_string();
        assert!(e.contains("denied"), "{e}");
    }

    #[test]
    fn the_user_folder_follows_xdg() {
        let d = user_dir(Some(OsStr::new("/x")), Some(OsStr::new("/h"))).unwrap();
        assert_eq!(d, Path::new("/x/agri/aircraft"));
        let d = user_dir(Some(OsStr::new("")), Some(OsStr::new("/h"))).unwrap();
        assert_eq!(d, Path::new("/h/.config/agri/aircraft"));
        assert_eq!(user_dir(None, None), None);
    }
}
