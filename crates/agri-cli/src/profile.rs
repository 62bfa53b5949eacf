//! Aircraft profiles: `--aircraft NAME|FILE.toml` sets every vehicle option at once from a TOML
//! file whose keys are the options' names with underscores (`turn_radius = 2.0` for
//! `--turn-radius 2`). A profile is applied before clap parses the command line: each of its
//! options that the command takes and the command line does not give is added to the arguments,
//! so options typed out override the profile and a profile plans exactly as the same options
//! typed out. Profiles are looked up as a file (a name with a `/` or ending in `.toml`), then in
//! the user's folder (`$XDG_CONFIG_HOME/agri/aircraft/NAME.toml`, else
//! `~/.config/agri/aircraft/`), then among the built-in ones (`crates/agri-core/aircraft/`). The
//! profiles themselves, their checks and the lookup are [`agri_core::aircraft`]'s.

use agri_core::aircraft::{self, Profile};
use agri_core::AgriError;
use std::ffi::OsString;

/// Finds the profile `name`: a file, a profile of the user's folder, or a built-in one.
pub fn find(name: &str) -> Result<Profile, AgriError> {
    aircraft::find(name, aircraft::env_user_dir().as_deref(), &|p| std::fs::read_to_string(p))
}

/// The options of a profile as (flag name, value as the command line spells it) pairs, each
/// checked by [`aircraft::parse`].
pub fn options(profile: &Profile) -> Result<Vec<(String, String)>, AgriError> {
    Ok(aircraft::parse(profile)?.into_iter().map(|o| (o.spec.name.to_string(), o.value.to_string())).collect())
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
pub fn apply(args: Vec<OsString>, cmd: &clap::Command) -> Result<(Vec<OsString>, Vec<String>), AgriError> {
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
