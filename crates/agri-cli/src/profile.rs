//! Aircraft profiles: `--aircraft NAME|FILE.toml` sets every vehicle option at once from a TOML
//! file whose keys are the options' names with underscores (`turn_radius = 2.0` for
//! `--turn-radius 2`). A profile is applied before clap parses the command line: each of its
//! options that the command takes and the command line does not give is added to the arguments,
//! so options typed out override the profile and a profile plans exactly as the same options
//! typed out. Profiles are looked up as a file (a name with a `/` or ending in `.toml`), then in
//! the user's folder (`$XDG_CONFIG_HOME/agri/aircraft/NAME.toml`, else
//! `~/.config/agri/aircraft/`), then among the built-in ones (`crates/agri-cli/aircraft/`).

use agri_core::config::{option_spec, OptionSpec, OptionValue};
use agri_core::mission::options::mission_option_spec;
use std::ffi::OsString;
use std::path::{Path, PathBuf};

/// The built-in profiles: name and TOML text (with its sources in the comments).
pub const BUILT_IN: &[(&str, &str)] = &[
    ("small-multirotor", include_str!("../aircraft/small-multirotor.toml")),
    ("large-multirotor", include_str!("../aircraft/large-multirotor.toml")),
    ("helicopter", include_str!("../aircraft/helicopter.toml")),
];

/// A profile that cannot be used: the message names the profile (its file) and the key.
#[derive(Debug)]
pub struct ProfileError(pub String);

impl std::fmt::Display for ProfileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ProfileError {}

/// A profile found: where it came from (a file, or `built-in NAME`) and its text.
#[derive(Debug, Clone)]
pub struct Profile {
    /// The file, or `built-in NAME`.
    pub source: String,
    /// The TOML text.
    pub text: String,
}

/// The user's profile folder: `$XDG_CONFIG_HOME/agri/aircraft`, else `$HOME/.config/agri/aircraft`.
pub fn user_dir() -> Option<PathBuf> {
    let base = match std::env::var_os("XDG_CONFIG_HOME").filter(|v| !v.is_empty()) {
        Some(x) => PathBuf::from(x),
        None => PathBuf::from(std::env::var_os("HOME").filter(|v| !v.is_empty())?).join(".config"),
    };
    Some(base.join("agri").join("aircraft"))
}

/// Finds the profile `name`: a file, a profile of the user's folder, or a built-in one.
pub fn find(name: &str) -> Result<Profile, ProfileError> {
    let as_file = name.contains('/') || name.contains(std::path::MAIN_SEPARATOR) || name.ends_with(".toml");
    if as_file {
        return read_file(Path::new(name));
    }
    if let Some(p) = user_dir().map(|d| d.join(format!("{name}.toml"))).filter(|p| p.is_file()) {
        return read_file(&p);
    }
    match BUILT_IN.iter().find(|(n, _)| *n == name) {
        Some((n, text)) => Ok(Profile { source: format!("built-in {n}"), text: (*text).to_string() }),
        None => Err(ProfileError(format!(
            "--aircraft {name}: no such profile (built-in: {}; or a FILE.toml, or {name}.toml in {})",
            BUILT_IN.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", "),
            user_dir().map_or("~/.config/agri/aircraft".to_string(), |d| d.display().to_string())
        ))),
    }
}

fn read_file(p: &Path) -> Result<Profile, ProfileError> {
    let text = std::fs::read_to_string(p)
        .map_err(|e| ProfileError(format!("aircraft profile {}: cannot read it: {e}", p.display())))?;
    Ok(Profile { source: p.display().to_string(), text })
}

/// The options of a profile as (flag name, value) pairs, in the file's order, each checked:
/// a known option (plan or mission), a value of the option's kind (a number, an integer, one of
/// its words).
pub fn options(profile: &Profile) -> Result<Vec<(String, String)>, ProfileError> {
    let src = &profile.source;
    let table: toml::Table = (profile.text.parse())
        .map_err(|e: toml::de::Error| ProfileError(format!("aircraft profile {src}: not TOML: {}", e.message())))?;
    let mut out = Vec::with_capacity(table.len());
    for (key, value) in &table {
        let flag = key.replace('_', "-");
        let bad = |what: String| ProfileError(format!("aircraft profile {src}: key {key}: {what}"));
        let spec: &OptionSpec = match option_spec(&flag).or_else(|| mission_option_spec(&flag)) {
            Some(s) if s.cli => s,
            _ => {
                return Err(
                    bad("not an option (keys are the options' names with underscores, e.g. turn_radius)".into()),
                )
            }
        };
        let text = match value {
            toml::Value::String(s) => s.clone(),
            toml::Value::Integer(i) => i.to_string(),
            toml::Value::Float(f) if f.is_finite() => f.to_string(),
            toml::Value::Float(f) => return Err(bad(format!("must be a finite number, got {f}"))),
            other => return Err(bad(format!("must be a number or a word, got {}", other.type_str()))),
        };
        let numeric = matches!(value, toml::Value::Integer(_) | toml::Value::Float(_));
        match spec.default {
            OptionValue::Float(_) if !numeric => return Err(bad(format!("must be a number, got {text:?}"))),
            OptionValue::Int(_) if !matches!(value, toml::Value::Integer(i) if *i >= 0) => {
                return Err(bad(format!("must be a whole number 0 or more, got {text}")))
            }
            _ => {}
        }
        if !spec.choices.is_empty() && !spec.choices.contains(&text.as_str()) {
            return Err(bad(format!("must be one of {}, got {text:?}", spec.choices.join(", "))));
        }
        out.push((flag, text));
    }
    Ok(out)
}

/// The name given to `--aircraft` in `args` (`--aircraft NAME` or `--aircraft=NAME`), if any.
fn aircraft_arg(args: &[OsString]) -> Option<String> {
    let mut it = args.iter().map(|a| a.to_string_lossy());
    while let Some(a) = it.next() {
        if a == "--" {
            return None;
        }
        if a == "--aircraft" {
            return it.next().map(|v| v.into_owned());
        }
        if let Some(v) = a.strip_prefix("--aircraft=") {
            return Some(v.to_string());
        }
    }
    None
}

/// `args` (the program's, with the program name first) with the profile of `--aircraft` applied:
/// after the subcommand, `--flag value` for each option of the profile that `cmd`'s subcommand
/// takes and `args` do not give. Returns the arguments and the flags the profile set.
pub fn apply(args: Vec<OsString>, cmd: &clap::Command) -> Result<(Vec<OsString>, Vec<String>), ProfileError> {
    let Some(name) = aircraft_arg(&args) else { return Ok((args, Vec::new())) };
    let profile = find(&name)?;
    let opts = options(&profile)?;
    // The subcommand: the first word that names one (skipping the value of --aircraft).
    let mut at = None;
    let mut skip = false;
    for (i, a) in args.iter().enumerate().skip(1) {
        let a = a.to_string_lossy();
        if skip {
            skip = false;
            continue;
        }
        if a == "--aircraft" {
            skip = true;
            continue;
        }
        if !a.starts_with('-') {
            at = cmd.find_subcommand(a.as_ref()).map(|s| (i, s));
            break;
        }
    }
    let Some((i, sub)) = at else { return Ok((args, Vec::new())) };
    let given = |flag: &str| {
        args.iter().any(|a| {
            let a = a.to_string_lossy();
            a == format!("--{flag}") || a.starts_with(&format!("--{flag}="))
        })
    };
    let mut added: Vec<OsString> = Vec::new();
    let mut set = Vec::new();
    for (flag, value) in opts {
        let takes = sub.get_arguments().any(|a| a.get_long() == Some(flag.as_str()));
        if takes && !given(&flag) {
            added.push(format!("--{flag}").into());
            added.push(value.into());
            set.push(flag);
        }
    }
    let mut out = args;
    out.splice(i + 1..i + 1, added);
    Ok((out, set))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_profiles_are_valid() {
        for (name, text) in BUILT_IN {
            let p = Profile { source: format!("built-in {name}"), text: (*text).to_string() };
            let o = options(&p).unwrap_or_else(|e| panic!("{e}"));
            assert!(o.iter().any(|(k, _)| k == "width"), "{name}");
            assert!(text.lines().next().is_some_and(|l| l.starts_with('#')), "{name}: its source in a comment");
        }
    }

    #[test]
    fn bad_profiles_name_the_key_and_the_file() {
        let check = |text: &str, needle: &str| {
            let p = Profile { source: "my.toml".into(), text: text.into() };
            let e = options(&p).unwrap_err().to_string();
            assert!(e.contains("my.toml") && e.contains(needle), "{e}");
        };
        check("wdth = 5", "key wdth: not an option");
        check("width = \"wide\"", "key width: must be a number");
        check("headland = 1.5", "key headland: must be a whole number");
        check("algo = \"spiral\"", "must be one of boustrophedon, grid");
        check("sprayer = \"hose\"", "key sprayer");
        check("width = [1, 2]", "got array");
        check("width = 5\nwidth = 6", "not TOML");
    }
}
