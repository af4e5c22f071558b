//! The macro that turns the one list of settings ([`super`]) into everything that names them:
//! the [`Settings`](super::Settings) struct and its `arcbake.toml` keys, how layers combine,
//! the defaults, the checks, the command line's flags ([`Flag`]) and the structs of a config
//! file. Adding a setting is one entry in that list (and the line of
//! [`Settings::options`](super::Settings::options) that gives it its effect).

/// How a setting is given on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FlagKind {
    /// A switch without a value (`--keep-original`).
    Switch,
    /// One value (`--fps N`).
    Value {
        /// The value's name in `--help` (`N`).
        value_name: &'static str,
    },
    /// One value of a fixed set (`--interpolation KIND`).
    Choice {
        /// The value's name in `--help`.
        value_name: &'static str,
    },
    /// A value that may be given again, each adding to a list (`--node NAME`).
    List {
        /// The value's name in `--help`.
        value_name: &'static str,
    },
}

/// One setting as the command line shows it (see [`Settings::flags`](super::Settings::flags)):
/// everything `--help` says of it comes from the setting's declaration.
#[derive(Clone, Debug, PartialEq)]
pub struct Flag {
    /// The flag without its dashes, which is also the `arcbake.toml` key (`keep-original`).
    pub name: String,
    /// The setting's documentation, line by line as written: the first paragraph is the short
    /// help, the whole the long help.
    pub doc: &'static [&'static str],
    /// How it is given.
    pub kind: FlagKind,
    /// The `--help` section it is listed in (`Motion`, `Selection`, …).
    pub heading: &'static str,
    /// The default as `--help` shows it (`30`, `constant`, `keep t0 and t1`), if it shows one.
    pub default: Option<String>,
    /// For a [`FlagKind::Choice`], every value with a line about it.
    pub choices: Vec<(&'static str, &'static str)>,
    /// The flags it cannot be given with in one layer (the settings it is one choice with).
    pub conflicts: Vec<String>,
}

/// The `arcbake.toml` key and flag of the field `field` (`keep_original` → `keep-original`).
pub(super) fn flag_name(field: &str) -> String {
    field.replace('_', "-")
}

/// A setting's value read from the text of a flag.
pub(super) trait FromFlag: Sized {
    fn from_flag(text: &str) -> Result<Self, String>;
}

impl FromFlag for String {
    fn from_flag(text: &str) -> Result<Self, String> {
        Ok(text.to_string())
    }
}

impl FromFlag for f64 {
    fn from_flag(text: &str) -> Result<Self, String> {
        text.parse()
            .map_err(|_| format!("expected a number, got {text:?}"))
    }
}

impl FromFlag for bool {
    fn from_flag(text: &str) -> Result<Self, String> {
        text.parse()
            .map_err(|_| format!("expected true or false, got {text:?}"))
    }
}

impl FromFlag for crate::size::ByteSize {
    fn from_flag(text: &str) -> Result<Self, String> {
        text.parse()
    }
}

/// Declares every setting once. Each entry is the setting's doc comment (its `--help` text),
/// its field and type, and:
///
/// - `flag`: `switch`, `value("NAME")`, `choice("NAME", CHOICES)` (a `&[(name, help, _)]`) or
///   `list("NAME")`;
/// - `heading`: its `--help` section;
/// - `default`: the value reports show when no layer sets it (an `Option` of the type);
/// - `shown`: the default `--help` shows (an `Option<String>`);
/// - `layer`: how a later layer combines with an earlier one: `replace`, `union` (lists that
///   add up) or `together(a, b)` (settings that are one choice: a later layer that sets either
///   replaces both);
/// - `check`: `fn(&str, &T) -> Result<(), String>`, given the flag name and the value, whatever
///   layer it comes from.
///
/// The `$` first is passed through to the macro for config file structs it defines.
macro_rules! settings {
    (
        $d:tt
        $(
            $(#[doc = $doc:literal])*
            $field:ident: $ty:ty {
                flag: $kind:ident $(($($kind_arg:tt)*))?,
                heading: $heading:literal,
                default: $default:expr,
                shown: $shown:expr,
                layer: $layer:ident $(($($group:ident),*))?,
                check: $check:expr $(,)?
            }
        )*
    ) => {
        /// One layer of settings; `None` leaves the field to the layers below.
        ///
        /// The field names are the command line's flags and `arcbake.toml`'s keys (see
        /// [`Settings::flags`]); `table:FILE` speed curves and `allow-outside` folders read from a
        /// file are already resolved against its folder ([`Settings::resolve_paths`]).
        #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields, rename_all = "kebab-case")]
        #[allow(
            rustdoc::broken_intra_doc_links,
            rustdoc::invalid_html_tags,
            reason = "the fields' docs are their --help text, written for a terminal"
        )]
        pub struct Settings {
            $(
                $(#[doc = $doc])*
                pub $field: Option<$ty>,
            )*
        }

        impl Settings {
            /// `self` with every field `over` sets replaced by `over`'s (lists of folders add
            /// up; a duration or velocity replaces both).
            pub fn then(&self, over: &Settings) -> Settings {
                Settings {
                    $( $field: declare::settings!(@layer self, over, $field, $layer $(($($group),*))?), )*
                }
            }

            /// These settings with the library's default written into every unset field that has
            /// one (`duration`, `velocity` and `start` stay unset: keep the source's timing), as
            /// reports show them.
            pub fn with_defaults(&self) -> Settings {
                Settings {
                    $( $field: $default, )*
                }
                .then(self)
            }

            /// Checks every setting given, in the order they are declared.
            ///
            /// # Errors
            ///
            /// [`ErrorKind::Setting`] naming the first setting that is out of range or does
            /// not parse.
            pub fn check(&self) -> Result<(), ErrorKind> {
                $(
                    if let Some(v) = &self.$field {
                        let name = declare::flag_name(stringify!($field));
                        ($check)(&name, v).map_err(|problem| ErrorKind::Setting { name, problem })?;
                    }
                )*
                Ok(())
            }

            /// Every setting as the command line shows it, in the order they are declared.
            pub fn flags() -> Vec<Flag> {
                vec![
                    $(
                        Flag {
                            name: declare::flag_name(stringify!($field)),
                            doc: &[$($doc),*],
                            kind: declare::settings!(@kind $kind $(($($kind_arg)*))?),
                            heading: $heading,
                            default: $shown,
                            choices: declare::settings!(@choices $kind $(($($kind_arg)*))?),
                            conflicts: declare::settings!(@conflicts $field, $layer $(($($group),*))?),
                        },
                    )*
                ]
            }

            /// Sets the setting `flag` from the text of a command-line flag (a switch's is
            /// `true`; a list's value is added to the list) and checks it.
            ///
            /// # Errors
            ///
            /// The text does not parse, the value is out of range, or there is no such setting.
            pub fn set_flag(&mut self, flag: &str, text: &str) -> Result<(), String> {
                $(
                    if flag == declare::flag_name(stringify!($field)) {
                        declare::settings!(@set self.$field, $ty, text, $kind);
                        let v = self.$field.as_ref().expect("just set");
                        return ($check)(flag, v);
                    }
                )*
                Err(format!("there is no setting {flag:?}"))
            }
        }

        /// A struct `$name` of every setting plus the fields `$extra`, as a config file holds
        /// them (flat, unknown keys refused with their line), and its settings.
        macro_rules! config_struct {
            ($d name:ident { $d ($d (#[$d meta:meta])* $d extra:ident: $d extra_ty:ty),* $d (,)? }) => {
                #[derive(Debug, Deserialize)]
                #[serde(deny_unknown_fields, rename_all = "kebab-case")]
                struct $d name {
                    $d ($d (#[$d meta])* $d extra: $d extra_ty,)*
                    $( $field: Option<toml::Spanned<$ty>>, )*
                }

                impl $d name {
                    fn settings(&self) -> Settings {
                        Settings {
                            $( $field: self.$field.as_ref().map(|v| v.get_ref().clone()), )*
                        }
                    }

                    /// Where the value of the setting `name` (its key, `keep-original`) is in
                    /// the file's text, bytes.
                    fn span_of(&self, name: &str) -> Option<std::ops::Range<usize>> {
                        $(
                            if name == stringify!($field).replace('_', "-") {
                                return self.$field.as_ref().map(toml::Spanned::span);
                            }
                        )*
                        None
                    }
                }
            };
        }
        pub(crate) use config_struct;
    };

    (@layer $a:ident, $b:ident, $field:ident, replace) => {
        $b.$field.clone().or_else(|| $a.$field.clone())
    };
    (@layer $a:ident, $b:ident, $field:ident, union) => {
        match (&$a.$field, &$b.$field) {
            (Some(x), Some(y)) => {
                let mut all = x.clone();
                all.extend(y.iter().filter(|f| !x.contains(f)).cloned());
                Some(all)
            }
            (x, y) => y.clone().or_else(|| x.clone()),
        }
    };
    (@layer $a:ident, $b:ident, $field:ident, together($($group:ident),*)) => {
        if false $(|| $b.$group.is_some())* {
            $b.$field.clone()
        } else {
            $a.$field.clone()
        }
    };

    (@kind switch) => { FlagKind::Switch };
    (@kind value($value_name:literal)) => { FlagKind::Value { value_name: $value_name } };
    (@kind choice($value_name:literal, $choices:expr)) => {
        FlagKind::Choice { value_name: $value_name }
    };
    (@kind list($value_name:literal)) => { FlagKind::List { value_name: $value_name } };

    (@choices choice($value_name:literal, $choices:expr)) => {
        $choices.iter().map(|c| (c.0, c.1)).collect()
    };
    (@choices $($other:tt)*) => { Vec::new() };

    (@conflicts $field:ident, together($($group:ident),*)) => {
        [$(stringify!($group)),*]
            .into_iter()
            .filter(|g| *g != stringify!($field))
            .map(declare::flag_name)
            .collect()
    };
    (@conflicts $field:ident, $($other:tt)*) => { Vec::new() };

    (@set $slot:expr, $ty:ty, $text:ident, switch) => {
        $slot = Some(<$ty as declare::FromFlag>::from_flag("true")?)
    };
    (@set $slot:expr, $ty:ty, $text:ident, value) => {
        $slot = Some(<$ty as declare::FromFlag>::from_flag($text)?)
    };
    (@set $slot:expr, $ty:ty, $text:ident, choice) => {
        $slot = Some(<$ty as declare::FromFlag>::from_flag($text)?)
    };
    (@set $slot:expr, $ty:ty, $text:ident, list) => {
        $slot.get_or_insert_with(Vec::new).push($text.to_string())
    };
}

pub(super) use settings;
