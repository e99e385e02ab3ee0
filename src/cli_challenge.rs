//! The command line's `challenge` commands: a teacher's class, a
//! student's experiments and submission, the teacher's grading.

use std::path::PathBuf;

use clap::{Args, Subcommand};

/// `beamlab challenge` arguments.
#[derive(Args, Debug)]
pub(crate) struct ChallengeArgs {
    /// What to do.
    #[command(subcommand)]
    pub(crate) action: ChallengeAction,
}

/// The challenge commands.
#[derive(Subcommand, Debug)]
pub(crate) enum ChallengeAction {
    /// Make a class: N challenges (mystery beams), the teacher's
    /// answers.csv and the class key.
    New {
        /// How many challenges.
        #[arg(long)]
        count: u32,
        /// The class's seed: the same seed makes the same class.
        #[arg(long)]
        seed: u64,
        /// easy, medium or hard.
        #[arg(long, default_value = "easy")]
        difficulty: String,
        /// The scene whose hub, move and model the beams are put on.
        #[arg(long, default_value = "scenes/seed-paper-shapers.toml")]
        base: PathBuf,
        /// The folder to write the class into (refused if it holds one).
        #[arg(long)]
        out: PathBuf,
    },
    /// Run a virtual experiment on a challenge's hidden beam, measured by
    /// its accelerometer, and write the record.
    Experiment {
        /// The challenge file.
        file: PathBuf,
        /// tap (a release from a deflection), chirp (the hub swept
        /// 0.5–30 Hz) or step (the standard move, unshaped).
        #[arg(long)]
        kind: String,
        /// The sample rate (Hz) [default: the sensor's fastest].
        #[arg(long)]
        rate: Option<f64>,
        /// The record's length (s) [default: the experiment's own].
        #[arg(long)]
        duration: Option<f64>,
        /// Where to write the record (CSV, for `beamlab identify`).
        #[arg(long)]
        csv: PathBuf,
    },
    /// Hand in a shaper for a challenge: its score on the hidden beam,
    /// written to a signed submission.
    Submit {
        /// The challenge file.
        file: PathBuf,
        /// The shaper's kind (zv, zvd, zvdd, mzv, ei, …).
        #[arg(long)]
        shaper: String,
        /// The frequency to design it at (Hz): your identified f1.
        #[arg(long)]
        freq: f64,
        /// The damping ratio to design it at: your identified ζ1.
        #[arg(long, default_value_t = 0.0)]
        damping: f64,
        /// Your name, as the grade table shows it.
        #[arg(long, default_value = "anonymous")]
        student: String,
        /// Where to write the submission.
        #[arg(long)]
        out: PathBuf,
    },
    /// Grade a class's submissions: a table per student and a histogram.
    Grade {
        /// The submissions.
        #[arg(required = true)]
        submissions: Vec<PathBuf>,
        /// The class's answers.csv.
        #[arg(long)]
        answers: PathBuf,
        /// The class's key file.
        #[arg(long)]
        key: PathBuf,
        /// Write the table as CSV.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Draw the class's scores as a histogram (PNG or SVG).
        #[arg(long)]
        png: Option<PathBuf>,
    },
}
