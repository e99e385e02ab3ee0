//! The command line's `challenge` commands: a teacher's class (exam or
//! practice), a student's experiments and submission, the teacher's
//! grading.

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
    /// Make a class: one challenge a student, the files to hand out in
    /// OUT/students and the teacher's (the class key, the hidden beams,
    /// the answers) in OUT/teacher.
    New {
        /// exam (files of records only, graded by the teacher) or practice
        /// (sealed beams, experiments and a score card at once; a student
        /// who reads beamlab's source can open them).
        #[arg(long)]
        mode: String,
        /// How many challenges (or give --students).
        #[arg(long, required_unless_present = "students")]
        count: Option<u32>,
        /// A roster: one student's name a line; a challenge each, made for
        /// that student.
        #[arg(long, conflicts_with = "count")]
        students: Option<PathBuf>,
        /// The seed the beams are drawn from: the same seed draws the same
        /// beams (the class key is new each time).
        #[arg(long)]
        seed: u64,
        /// easy, medium or hard.
        #[arg(long, default_value = "easy")]
        difficulty: String,
        /// The scene whose hub, move and model the beams are put on.
        #[arg(long, default_value = "scenes/seed-paper-shapers.toml")]
        base: PathBuf,
        /// An exam file's records, within the level's budget.
        #[arg(long, value_delimiter = ',', default_value = "tap,chirp,step")]
        records: Vec<String>,
        /// The folder to write the class into (refused if it holds one).
        #[arg(long)]
        out: PathBuf,
    },
    /// Run a virtual experiment on a practice challenge's sealed beam,
    /// measured by its accelerometer, and write the record (the count is
    /// kept in the challenge file).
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
    /// Hand in a shaper: from an exam file, a plain submission the
    /// teacher scores; from a practice challenge, its score card too.
    Submit {
        /// The exam file or practice challenge.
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
        /// Your name, as the grade table shows it [default: the one the
        /// exam file was made for].
        #[arg(long, default_value = "")]
        student: String,
        /// Where to write the submission.
        #[arg(long)]
        out: PathBuf,
    },
    /// Grade a class's submissions: every score computed on the hidden
    /// beams in the teacher's folder; a table per student and a histogram.
    Grade {
        /// The submissions.
        #[arg(required = true)]
        submissions: Vec<PathBuf>,
        /// The teacher's folder that `challenge new` wrote (OUT/teacher).
        #[arg(long)]
        teacher: PathBuf,
        /// Write the table as CSV.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Draw the class's scores as a histogram (PNG or SVG).
        #[arg(long)]
        png: Option<PathBuf>,
    },
}
