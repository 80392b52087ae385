//! `intent-teleop stream`: inspect a recorded master-motion stream, or convert it to the native
//! pose CSV.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::{Args, Subcommand, ValueEnum};
use intent_teleop::kinematics::Chain;
use intent_teleop::operator::streams::{
    detect_format, mcap_topics, read_stream, ReadOptions, RecordedStream, StreamFormat,
    StreamSummary, TopicInfo, GAP_FACTOR, USF_DEFAULT_RATE_HZ,
};
use serde::{Deserialize, Serialize};
use serde_json::json;

use super::output::{write_atomic, write_json};

#[derive(Debug, Subcommand)]
pub enum StreamCommand {
    /// Print what to check first about a recording: format, samples, duration, sample rate and
    /// jitter, gaps, clutch periods, position and orientation ranges, and warnings.
    #[command(after_help = "Examples:\n  \
        intent-teleop stream inspect data/recordings/wpi_geomagic_touch_pose.csv\n  \
        intent-teleop stream inspect data/recordings/usf_omni_increments_trans.txt --rate 100\n  \
        intent-teleop stream inspect data/recordings/wpi_geomagic_touch_pose.mcap --topic /phantom/pose\n  \
        intent-teleop stream inspect data/recordings/wpi_geomagic_touch_joints.csv \\\n      \
        --urdf data/recordings/geomagic.urdf --base base --tip stylus\n\n\
        Formats: pose-csv (t,x,y,z,qx,qy,qz,qw,button; s, m), usf (dx dy dz wx wy wz; mm, deg),\n\
        joint-csv (t,<joint names>; s, rad; needs --urdf), mcap (ROS 2, PoseStamped or JointState).")]
    Inspect(InspectArgs),
    /// Convert any readable stream to the native pose CSV: stylus poses in the device's base
    /// frame, metres, unit quaternions with qw >= 0, full-precision numbers.
    #[command(after_help = "Examples:\n  \
        intent-teleop stream convert data/recordings/wpi_geomagic_touch_pose.mcap --to pose-csv pose.csv\n  \
        intent-teleop stream convert data/recordings/wpi_geomagic_touch_pose.mcap --topic /phantom/joint_states \\\n      \
        --urdf data/recordings/geomagic.urdf --base base --tip stylus --to pose-csv pose.csv\n  \
        intent-teleop stream convert data/recordings/usf_omni_increments_trans.txt --to pose-csv usf_pose.csv")]
    Convert(ConvertArgs),
}

/// The input formats on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
enum FormatArg {
    #[default]
    /// From the file's extension and content.
    Auto,
    /// The native pose CSV.
    PoseCsv,
    /// The USF increment text.
    Usf,
    /// Device joint angles as CSV (needs --urdf).
    JointCsv,
    /// ROS 2 MCAP.
    Mcap,
}

/// The output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum OutFormat {
    /// The native pose CSV.
    PoseCsv,
}

#[derive(Debug, Clone, Default, Args, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputArgs {
    /// The recording to read.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Its format.
    #[arg(long, value_enum, default_value_t = FormatArg::Auto)]
    format: FormatArg,
    /// The MCAP topic to read (default: the file's only PoseStamped topic).
    #[arg(long, value_name = "TOPIC")]
    topic: Option<String>,
    /// The device's URDF, to turn joint angles into stylus poses (joint CSV, JointState).
    #[arg(long, value_name = "FILE", requires_all = ["base", "tip"])]
    urdf: Option<PathBuf>,
    /// The device chain's base link (with --urdf).
    #[arg(long, value_name = "LINK", requires = "urdf")]
    base: Option<String>,
    /// The device chain's tip link, the stylus (with --urdf).
    #[arg(long, value_name = "LINK", requires = "urdf")]
    tip: Option<String>,
    /// The sample rate of the USF increment text, which has no timestamps, Hz [default: 100].
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    rate: Option<f64>,
    /// Refuse a cut last line (or a cut MCAP file) instead of skipping it with a warning.
    #[arg(long)]
    strict: bool,
}

#[derive(Debug, Args)]
pub struct InspectArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
pub struct ConvertArgs {
    #[command(flatten)]
    input: InputArgs,
    /// The output format.
    #[arg(long, value_enum, value_name = "FORMAT")]
    to: OutFormat,
    /// The file to write.
    #[arg(value_name = "OUT")]
    out: PathBuf,
}

impl InputArgs {
    /// The same arguments with every path absolute.
    pub fn absolute(&self) -> anyhow::Result<Self> {
        let abs = super::output::absolute;
        Ok(Self {
            file: abs(&self.file)?,
            urdf: self.urdf.as_deref().map(abs).transpose()?,
            ..self.clone()
        })
    }

    /// The files the stream is read from (the recording, and the device's URDF if any).
    pub fn files(&self) -> Vec<&Path> {
        std::iter::once(self.file.as_path())
            .chain(self.urdf.as_deref())
            .collect()
    }

    /// The recording's file name, as a label.
    pub fn file_name(&self) -> String {
        self.file
            .file_name()
            .map_or("recording".into(), |n| n.to_string_lossy().into_owned())
    }
}

pub fn run(cmd: StreamCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        StreamCommand::Inspect(args) => inspect(args),
        StreamCommand::Convert(args) => convert(args),
    }
}

/// Reads the recording that `args` names.
pub fn load_stream(args: &InputArgs) -> anyhow::Result<RecordedStream> {
    Ok(load(args)?.stream)
}

/// A stream read from a file, and what else the file says about itself.
struct Loaded {
    stream: RecordedStream,
    topics: Option<Vec<TopicInfo>>,
}

fn load(args: &InputArgs) -> anyhow::Result<Loaded> {
    let path = &args.file;
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    let format = match args.format {
        FormatArg::Auto => {
            let name = path.file_name().map(|n| n.to_string_lossy());
            let head = &bytes[..bytes.len().min(4096)];
            detect_format(name.as_deref(), head)
                .with_context(|| format!("reading {}", path.display()))?
        }
        FormatArg::PoseCsv => StreamFormat::PoseCsv,
        FormatArg::Usf => StreamFormat::Usf,
        FormatArg::JointCsv => StreamFormat::JointCsv,
        FormatArg::Mcap => StreamFormat::Mcap,
    };
    let context = || format!("reading {} as {format}", path.display());
    if args.topic.is_some() && format != StreamFormat::Mcap {
        bail!("{}: --topic is for MCAP files", context());
    }
    if args.rate.is_some() && format != StreamFormat::Usf {
        bail!(
            "{}: --rate is for the USF increment text, which has no timestamps",
            context()
        );
    }
    if args.urdf.is_some() && matches!(format, StreamFormat::PoseCsv | StreamFormat::Usf) {
        bail!(
            "{}: --urdf is for joint angles (joint CSV, MCAP JointState)",
            context()
        );
    }
    let chain = args
        .urdf
        .as_deref()
        .map(|urdf| load_chain(urdf, args))
        .transpose()?;
    let options = ReadOptions {
        strict: args.strict,
        usf_rate_hz: args.rate.unwrap_or(USF_DEFAULT_RATE_HZ),
    };
    let stream = read_stream(
        format,
        &bytes[..],
        args.topic.as_deref(),
        chain.as_ref(),
        &options,
    )
    .with_context(context)?;
    let topics = match format {
        StreamFormat::Mcap => Some(mcap_topics(&bytes[..]).with_context(context)?),
        _ => None,
    };
    Ok(Loaded { stream, topics })
}

fn load_chain(urdf: &Path, args: &InputArgs) -> anyhow::Result<Chain> {
    let text = std::fs::read_to_string(urdf)
        .with_context(|| format!("reading the URDF {}", urdf.display()))?;
    let (base, tip) = (
        args.base.as_deref().unwrap_or(""),
        args.tip.as_deref().unwrap_or(""),
    );
    Chain::from_urdf_str(&text, base, tip)
        .with_context(|| format!("building the chain {base} -> {tip} from {}", urdf.display()))
}

fn inspect(args: InspectArgs) -> anyhow::Result<ExitCode> {
    let loaded = load(&args.input)?;
    let summary = loaded.stream.summary();
    let mut out = std::io::stdout().lock();
    if args.json {
        let mut value = serde_json::to_value(&summary)?;
        value["file"] = json!(args.input.file.display().to_string());
        value["start_stamp_ns"] = json!(loaded.stream.start_stamp_ns);
        if let Some(topics) = &loaded.topics {
            value["topics"] = topics
                .iter()
                .map(|t| json!({"topic": t.topic, "type": t.schema, "encoding": t.message_encoding, "messages": t.messages}))
                .collect();
        }
        write_json(&mut out, &value)?;
    } else {
        print_summary(
            &mut out,
            &args.input.file,
            &loaded.stream,
            &summary,
            loaded.topics.as_deref(),
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

fn ms(s: f64) -> String {
    format!("{:.3} ms", s * 1e3)
}

fn print_summary(
    out: &mut dyn Write,
    file: &Path,
    stream: &RecordedStream,
    s: &StreamSummary,
    topics: Option<&[TopicInfo]>,
) -> std::io::Result<()> {
    const MAX_LISTED: usize = 10;
    writeln!(out, "file         {}", file.display())?;
    let mut format = s.format.to_string();
    if let Some(topic) = &s.topic {
        format += &format!(", topic {topic}");
    }
    if let Some(frame) = &s.frame_id {
        let frame = if frame.is_empty() { "\"\"" } else { frame };
        format += &format!(", frame {frame}");
    }
    writeln!(out, "format       {format}")?;
    if let Some(ns) = stream.start_stamp_ns {
        writeln!(
            out,
            "start        {}.{:09} s UNIX",
            ns.div_euclid(1_000_000_000),
            ns.rem_euclid(1_000_000_000)
        )?;
    }
    writeln!(out, "samples      {}", s.samples)?;
    writeln!(out, "duration     {:.3} s", s.duration_s)?;
    match (s.rate_hz, s.dt) {
        (Some(rate), Some(dt)) if s.synthetic_times => {
            writeln!(
                out,
                "rate         {rate:.2} Hz (given; the file has no timestamps, dt {})",
                ms(dt.median_s)
            )?;
        }
        (Some(rate), Some(dt)) => {
            writeln!(
                out,
                "rate         {rate:.2} Hz (median dt {})",
                ms(dt.median_s)
            )?;
            writeln!(
                out,
                "jitter       dt min {}, max {}, std {}",
                ms(dt.min_s),
                ms(dt.max_s),
                ms(dt.std_s)
            )?;
            if s.gaps.is_empty() {
                writeln!(
                    out,
                    "gaps         none (no dt over {GAP_FACTOR} x median = {})",
                    ms(GAP_FACTOR * dt.median_s)
                )?;
            } else {
                writeln!(
                    out,
                    "gaps         {} with dt over {GAP_FACTOR} x median = {}:",
                    s.gaps.len(),
                    ms(GAP_FACTOR * dt.median_s)
                )?;
                for g in s.gaps.iter().take(MAX_LISTED) {
                    writeln!(
                        out,
                        "               t = {:.3} s -> {:.3} s ({}), before sample {}",
                        g.from_s,
                        g.to_s,
                        ms(g.to_s - g.from_s),
                        g.index
                    )?;
                }
                if s.gaps.len() > MAX_LISTED {
                    writeln!(
                        out,
                        "               ... and {} more",
                        s.gaps.len() - MAX_LISTED
                    )?;
                }
            }
        }
        _ => writeln!(out, "rate         - (fewer than two samples)")?,
    }
    let held: usize = s.clutch_periods.iter().map(|p| p.samples).sum();
    let clutch_note = if stream.format == StreamFormat::PoseCsv {
        ""
    } else {
        " (the format records no buttons: held throughout)"
    };
    match s.clutch_periods.len() {
        0 => writeln!(out, "clutch       never held")?,
        n => {
            writeln!(
                out,
                "clutch       held in {held} of {} samples, {n} period{}{clutch_note}:",
                s.samples,
                if n == 1 { "" } else { "s" }
            )?;
            for p in s.clutch_periods.iter().take(MAX_LISTED) {
                writeln!(
                    out,
                    "               t = {:.3} s -> {:.3} s ({} samples)",
                    p.from_s, p.to_s, p.samples
                )?;
            }
            if n > MAX_LISTED {
                writeln!(out, "               ... and {} more", n - MAX_LISTED)?;
            }
        }
    }
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        let (lo, hi) = (s.position_min_m[k] * 1e3, s.position_max_m[k] * 1e3);
        writeln!(
            out,
            "{}{axis}  {lo:9.3} .. {hi:9.3} mm (range {:.3} mm)",
            if k == 0 {
                "position     "
            } else {
                "             "
            },
            hi - lo
        )?;
    }
    writeln!(
        out,
        "orientation  {:.2} .. {:.2} deg from the base frame; at most {:.2} deg from the first sample",
        s.angle_from_base_rad[0].to_degrees(),
        s.angle_from_base_rad[1].to_degrees(),
        s.max_turn_from_start_rad.to_degrees()
    )?;
    if let (Some(p), Some(r)) = (s.largest_position_step, s.largest_rotation_step) {
        writeln!(
            out,
            "largest step {:.3} mm at t = {:.3} s (sample {}); {:.3} deg at t = {:.3} s (sample {})",
            p.size * 1e3,
            p.t_s,
            p.index,
            r.size.to_degrees(),
            r.t_s,
            r.index
        )?;
    }
    if let Some(topics) = topics {
        writeln!(out, "topics       {}", topics.len())?;
        for t in topics {
            writeln!(out, "               {t}")?;
        }
    }
    if s.warnings.is_empty() {
        writeln!(out, "warnings     none")?;
    } else {
        writeln!(out, "warnings     {}", s.warnings.len())?;
        for w in &s.warnings {
            writeln!(out, "               {w}")?;
        }
    }
    Ok(())
}

fn convert(args: ConvertArgs) -> anyhow::Result<ExitCode> {
    let loaded = load(&args.input)?;
    let stream = &loaded.stream;
    match args.to {
        OutFormat::PoseCsv => write_atomic(&args.out, |w| {
            stream.write_pose_csv(w)?;
            Ok(())
        })?,
    }
    for w in &stream.warnings {
        eprintln!("warning: {}: {w}", args.input.file.display());
    }
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "wrote {} samples ({:.3} s) from {} ({}) to {}",
        stream.len(),
        stream.duration_s(),
        args.input.file.display(),
        stream.format,
        args.out.display()
    )?;
    Ok(ExitCode::SUCCESS)
}
