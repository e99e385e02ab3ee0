//! The `beamlab` command line: parses the arguments and hands each subcommand
//! to its file in `commands/` (the window is `beamlab::app`).
//! Exit codes: 0 success, 2 bad input, 1 failure at run time.

use std::process::ExitCode;

use clap::Parser;

use beamlab::scene;

mod cli;
mod cli_challenge;
mod cli_live;
mod cli_track;
mod cli_tune;
mod commands;
mod failure;

use cli::{Cli, Command, Overrides};
use commands::identify::identify_cmd;
use commands::load;
use commands::render::render;
use commands::run::{compare_cmd, modes, simulate};
use commands::shaper::shaper;
use failure::{BadInput, Failure};

/// The default scene, one of the shipped ones (`scene::library`): the
/// seed beam shaped by ZV, with the unshaped run beside it as a ghost.
const DEFAULT_SCENE_PATH: &str = "scenes/seed-paper-shapers.toml";

/// The default scene's text, as shipped (a user's own file at that path
/// does not replace the built-in default).
fn default_scene() -> &'static str {
    scene::library::shipped(std::path::Path::new(DEFAULT_SCENE_PATH))
        .expect("the default scene is among the shipped files (build.rs)")
}

fn main() -> ExitCode {
    // a closed pipe (`beamlab ... | head`) ends the program quietly, with
    // the status a Unix tool has when SIGPIPE ends it (128 + 13), instead
    // of a panic in the next print (Rust ignores SIGPIPE, and unsafe code
    // is forbidden here, so the print's panic is caught instead)
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.contains("failed printing to stdout") && message.contains("Broken pipe") {
            std::process::exit(141);
        }
        default_hook(info);
    }));
    env_logger::Builder::from_env(
        env_logger::Env::default().default_filter_or("warn,beamlab=info"),
    )
    .init();
    let cli = Cli::parse();
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {:#}", f.error);
            ExitCode::from(f.code)
        }
    }
}

/// `beamlab keys`: every scene key, as text or as Markdown.
fn keys(markdown: bool) -> Result<(), Failure> {
    use beamlab::scene::schema;
    print!(
        "{}",
        if markdown {
            schema::markdown()
        } else {
            schema::text()
        }
    );
    Ok(())
}

fn dispatch(cli: Cli) -> Result<(), Failure> {
    let o = cli.overrides.clone();
    match cli.command {
        None => {
            // a challenge opens in challenge mode over the default scene
            let mut cli = cli;
            let challenge = cli
                .scene
                .take_if(|p| scene::library::read(p).is_ok_and(|t| scene::is_challenge(&t)));
            let scene = match &cli.scene {
                Some(p) => load(p, &o)?,
                None => scene::load_str(
                    default_scene(),
                    &format!("{DEFAULT_SCENE_PATH} (built in)"),
                    &o.set,
                )?,
            };
            if cli.screenshot.is_some() && cli.exit_after_frames.is_none() {
                return Err(BadInput("--screenshot needs --exit-after-frames N".into()).into());
            }
            // the text the window edits and saves: the file (or the built-in
            // scene) with the --set overrides written in
            let mut doc = match &cli.scene {
                Some(p) => scene::edit::SceneDoc::open(p)?.0,
                None => scene::edit::SceneDoc::new(default_scene(), None),
            };
            let edits: Vec<scene::edit::Edit> = scene::edit::Edit::from_set_pairs(&o.set);
            if !edits.is_empty() {
                doc.apply(&edits)
                    .map_err(|e| BadInput(format!("--set {e}")))?;
            }
            beamlab::app::run(
                doc,
                scene,
                beamlab::app::AppOptions {
                    exit_after_frames: cli.exit_after_frames,
                    screenshot: cli.screenshot,
                    record: cli.record,
                    present: cli.present,
                    lesson: cli.lesson,
                    library: cli.library,
                    live: cli.live_source,
                    size: cli.size.unwrap_or((1280, 800)),
                    msaa: cli.window_msaa.as_deref().and_then(|m| m.parse().ok()),
                    scene_path: Some(
                        cli.scene
                            .clone()
                            .unwrap_or_else(|| DEFAULT_SCENE_PATH.into()),
                    ),
                    challenge,
                },
            )?;
            Ok(())
        }
        Some(Command::Simulate { scene, csv, json }) => {
            simulate(&load(&scene, &o)?, csv.as_deref(), json)
        }
        Some(Command::Modes { scene, json }) => modes(&load(&scene, &o)?, json),
        Some(Command::Shaper(args)) => shaper(&args),
        Some(Command::Compare {
            scene,
            shapers,
            json,
        }) => compare_cmd(&load(&scene, &o)?, &shapers, json),
        Some(Command::Render(mut args)) => {
            let (scene, step_set) = commands::render::scene_to_render(&mut args)?;
            // a lesson step's own scene: its run length bounds --time
            let step = Overrides {
                set: step_set.into_iter().chain(o.set.iter().cloned()).collect(),
            };
            render(&load(&scene, &step)?, &args, &o)
        }
        Some(Command::Recommend(args)) => {
            commands::robustness::recommend_cmd(&args, &load(&args.scene, &o)?, &o)
        }
        Some(Command::Robustness(args)) => {
            commands::robustness::robustness_cmd(&args, &load(&args.scene, &o)?, &o)
        }
        Some(Command::Identify(args)) => identify_cmd(&args, &o),
        Some(Command::Psd(args)) => commands::tune::psd_cmd(&args),
        Some(Command::Tune(args)) => commands::tune::tune_cmd(&args),
        Some(Command::Live(args)) => commands::live::live_cmd(&args),
        Some(Command::Track(args)) => commands::track::track_cmd(&args),
        Some(Command::Challenge(args)) => commands::challenge::challenge_cmd(&args.action),
        Some(Command::CliReference) => {
            print!("{}", cli::markdown_reference());
            Ok(())
        }
        Some(Command::Keys { markdown }) => keys(markdown),
    }
}
