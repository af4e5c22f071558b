//! The settings' flags, made from the library's declaration of each setting
//! ([`Settings::flags`]): name, help, default, heading and check come from there, so a setting
//! is declared once for the library, `arcbake.toml` and the command line.

use std::marker::PhantomData;

use arcbake::{Flag, FlagKind, Settings};
use clap::builder::{PossibleValue, PossibleValuesParser};
use clap::{Arg, ArgAction, ArgMatches, Args, Command, FromArgMatches};

/// Which settings a command takes.
pub(crate) trait Scope {
    /// Whether the command takes `flag`.
    fn takes(flag: &Flag) -> bool;
}

/// Every setting (`bake`).
#[derive(Debug)]
pub(crate) struct Bake;

impl Scope for Bake {
    fn takes(_: &Flag) -> bool {
        true
    }
}

/// The settings of the motion and of the input (`plot`, which writes no glTF).
#[derive(Debug)]
pub(crate) struct Plot;

impl Scope for Plot {
    fn takes(flag: &Flag) -> bool {
        flag.heading != "Output"
    }
}

/// The settings of the input alone (`check`, `inspect`).
#[derive(Debug)]
pub(crate) struct Input;

impl Scope for Input {
    fn takes(flag: &Flag) -> bool {
        flag.heading == "Input"
    }
}

/// The settings a command's flags set (only those given: the rest come from arcbake.toml or the
/// defaults).
#[derive(Debug)]
pub(crate) struct SettingFlags<S> {
    pub settings: Settings,
    scope: PhantomData<S>,
}

impl<S: Scope> Args for SettingFlags<S> {
    fn augment_args(cmd: Command) -> Command {
        Settings::flags()
            .iter()
            .filter(|f| S::takes(f))
            .fold(cmd, |cmd, f| cmd.arg(arg(f)))
    }

    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}

impl<S: Scope> FromArgMatches for SettingFlags<S> {
    fn from_arg_matches(matches: &ArgMatches) -> Result<Self, clap::Error> {
        let mut settings = Settings::default();
        for f in Settings::flags().iter().filter(|f| S::takes(f)) {
            let texts: Vec<&String> = match f.kind {
                FlagKind::Switch if matches.get_flag(&f.name) => vec![&f.name],
                FlagKind::Switch => Vec::new(),
                _ => matches
                    .get_many::<String>(&f.name)
                    .into_iter()
                    .flatten()
                    .collect(),
            };
            for text in texts {
                // Checked by the value parser already.
                settings
                    .set_flag(&f.name, text)
                    .map_err(|e| clap::Error::raw(clap::error::ErrorKind::ValueValidation, e))?;
            }
        }
        Ok(SettingFlags {
            settings,
            scope: PhantomData,
        })
    }

    fn update_from_arg_matches(&mut self, matches: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(matches)?;
        Ok(())
    }
}

/// The argument of `flag`: its help from the setting's documentation with its default, and its
/// values checked as the library checks the setting.
fn arg(flag: &Flag) -> Arg {
    let (help, long_help) = help(flag.doc, flag.default.as_deref());
    let mut arg = Arg::new(flag.name.clone())
        .long(flag.name.clone())
        .help(help)
        .help_heading(flag.heading);
    if let Some(long) = long_help {
        arg = arg.long_help(long);
    }
    for other in &flag.conflicts {
        arg = arg.conflicts_with(other.clone());
    }
    let name = flag.name.clone();
    let check = move |text: &str| -> Result<String, String> {
        Settings::default()
            .set_flag(&name, text)
            .map(|()| text.to_string())
    };
    match flag.kind {
        FlagKind::Switch => arg.action(ArgAction::SetTrue),
        // A value may start with '-' (`--forward -Z`, `--up-vector -1,0,0`, `--start -2`), and a
        // negative number is a value refused by the setting's check (`--fps -3`: "fps must be
        // positive"), not taken for a flag.
        FlagKind::Value { value_name } => arg
            .value_name(value_name)
            .action(ArgAction::Set)
            .allow_hyphen_values(true)
            .value_parser(check),
        FlagKind::List { value_name } => arg
            .value_name(value_name)
            .action(ArgAction::Append)
            .allow_negative_numbers(true)
            .value_parser(check),
        FlagKind::Choice { value_name } => arg
            .value_name(value_name)
            .action(ArgAction::Set)
            .value_parser(PossibleValuesParser::new(
                flag.choices
                    .iter()
                    .map(|(name, help)| PossibleValue::new(*name).help(*help)),
            )),
    }
}

/// The short and long help of a documentation (as clap makes them from a doc comment: the
/// first paragraph without its final period, and every paragraph), with `[default: …]` at the
/// end of the first sentence.
fn help(doc: &[&str], default: Option<&str>) -> (String, Option<String>) {
    let lines: Vec<&str> = doc
        .iter()
        .map(|l| l.strip_prefix(' ').unwrap_or(l))
        .collect();
    let mut paragraphs: Vec<String> = lines
        .split(|l| l.trim().is_empty())
        .filter(|p| !p.is_empty())
        .map(|p| p.iter().map(|l| l.trim()).collect::<Vec<_>>().join(" "))
        .collect();
    if paragraphs.is_empty() {
        paragraphs.push(String::new());
    }
    if let Some(d) = default {
        let first = &mut paragraphs[0];
        match first.strip_suffix('.') {
            Some(body) => *first = format!("{body} [default: {d}]."),
            None => first.push_str(&format!(" [default: {d}]")),
        }
    }
    let first = &paragraphs[0];
    let short = first.strip_suffix('.').unwrap_or(first).to_string();
    let long = (paragraphs.len() > 1).then(|| paragraphs.join("\n\n"));
    (short, long)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn help_is_made_as_from_a_doc_comment_with_the_default() {
        let doc = [
            " Output keys per second.",
            "",
            " Keys go at t0, t0 + 1/N,",
            " and at t1.",
        ];
        let (short, long) = help(&doc, Some("30"));
        assert_eq!(short, "Output keys per second [default: 30]");
        assert_eq!(
            long.as_deref(),
            Some("Output keys per second [default: 30].\n\nKeys go at t0, t0 + 1/N, and at t1.")
        );
        assert_eq!(
            help(
                &[" Mean speed (units/s); the duration becomes length / speed."],
                None
            ),
            (
                "Mean speed (units/s); the duration becomes length / speed".to_string(),
                None
            )
        );
    }
}
