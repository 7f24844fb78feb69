//! The arguments several subcommands share, and reading their files: where FK runs, how
//! position channels combine, the up axis, output formats and extensions. Every subcommand
//! imports this module; it imports none of them.

use clap::ValueEnum;

use crate::analysis::UpAxis;
use crate::pose::TranslationMode;
use crate::stage::UpChoice;

/// `--up`'s value: one of the six axis directions (`+y` and upper case are taken too).
pub fn up_axis_arg(text: &str) -> Result<UpAxis, String> {
    UpAxis::from_name(text)
        .ok_or_else(|| format!("expected one of x, -x, y, -y, z, -z; found `{text}`"))
}

/// `--up` where guessing is the default: `auto`, or one of the six axis directions.
pub fn up_choice_arg(text: &str) -> Result<UpChoice, String> {
    if text.eq_ignore_ascii_case("auto") {
        Ok(UpChoice::Auto)
    } else {
        up_axis_arg(text)
            .map(UpChoice::Fixed)
            .map_err(|error| error.replace("expected one of", "expected auto or one of"))
    }
}

/// Refuses an output file whose extension is not one of `known` (lower case, without the
/// dot), naming them: nothing is written under a name that says another format.
pub fn known_extension<'a>(output: &std::path::Path, known: &[&'a str]) -> anyhow::Result<&'a str> {
    let extension = output
        .extension()
        .map(|extension| extension.to_string_lossy().to_ascii_lowercase());
    let found = extension
        .as_deref()
        .and_then(|extension| known.iter().find(|&&name| name == extension));
    match found {
        Some(name) => Ok(name),
        None => anyhow::bail!(
            "-o {}: {}; it writes {}",
            output.display(),
            extension.map_or_else(
                || "no extension".to_owned(),
                |extension| format!("`.{extension}` is not a format it writes")
            ),
            known
                .iter()
                .map(|name| format!(".{name}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Csv,
    Json,
    /// A NumPy array, float32 `[frames, points, 3]` (every frame unless `--frame` is given),
    /// with the point names in OUT.json.
    Npy,
}

impl Format {
    fn extension(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Json => "json",
            Format::Npy => "npy",
        }
    }

    /// `--format` and `-o` together: the format asked for, whose extension the output must
    /// have, or the output's extension's format; CSV on standard output.
    pub fn for_output(
        asked: Option<Format>,
        output: Option<&std::path::Path>,
    ) -> anyhow::Result<Format> {
        let Some(output) = output else {
            return Ok(asked.unwrap_or(Format::Csv));
        };
        let all = [Format::Csv, Format::Json, Format::Npy];
        let named = match asked {
            Some(format) => known_extension(output, &[format.extension()])?,
            None => known_extension(output, &all.map(Format::extension))?,
        };
        Ok(all
            .into_iter()
            .find(|format| format.extension() == named)
            .unwrap_or(Format::Csv))
    }
}

/// Where forward kinematics runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Fk {
    /// On the CPU (`kinema::pose`).
    Cpu,
    /// In a compute shader (`kinema::gpu_fk`), on the GPU Kinema draws with.
    Gpu,
}

/// How position channels combine with OFFSET (docs/fk.md).
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Translation {
    /// Per joint, what its data shows: values near OFFSET replace it, values near zero are
    /// added to it (the default).
    Auto,
    /// Position channels replace OFFSET on every joint.
    Replace,
    /// OFFSET + position channels on every joint (the textbook sum).
    Add,
}

impl From<Translation> for TranslationMode {
    fn from(translation: Translation) -> TranslationMode {
        match translation {
            Translation::Auto => TranslationMode::Auto,
            Translation::Replace => TranslationMode::Replace,
            Translation::Add => TranslationMode::Add,
        }
    }
}

/// Opens a file for a subcommand, printing a parse error the compiler way.
pub fn open_or_report(path: &std::path::Path) -> Option<kinema_bvh::Bvh> {
    take_or_report(path, None)
}

/// `open_or_report`, the take `take` names (by name, else by index; `None`: the first).
pub fn take_or_report(path: &std::path::Path, take: Option<&str>) -> Option<kinema_bvh::Bvh> {
    import_or_report(path, take).map(|imported| imported.bvh)
}

/// Everything the file holds (its format, its units and axes, its takes), the take `take`
/// names; a failure printed the compiler way.
pub fn import_or_report(
    path: &std::path::Path,
    take: Option<&str>,
) -> Option<kinema_core::import::Imported> {
    let reading = kinema_core::import::Reading {
        take,
        ..Default::default()
    };
    match crate::motion_file::open_reading(path, reading) {
        Ok(imported) => Some(imported),
        Err(error) => {
            eprintln!("{error}");
            None
        }
    }
}

/// `--take NAME|N`: which take of a file that has several (an FBX file's animation stacks).
#[derive(clap::Args, Clone, Debug, Default)]
pub struct TakeArg {
    /// Which take to read of a file that has several (an FBX file's animation stacks): its
    /// name, or its index from 0 (`kinema info` lists them). Default: the first.
    #[arg(long, value_name = "NAME|N")]
    pub take: Option<String>,
}
