//! `beamlab robustness`: each shaper's residual over a grid of the true
//! beam's parameters (see `beamlab::sim::robustness`), printed as a summary,
//! and written as JSON, CSV and a PNG of heatmaps.

use std::io::Write as _;

use anyhow::Context as _;
use beamlab::scene::Scene;
use beamlab::scene::edit::{Edit, SceneDoc};
use beamlab::sim::robustness::{Candidate, RobustnessMap};
use beamlab::workflow::{self, BadSetting};

use crate::cli::{Overrides, RobustnessArgs};
use crate::failure::{BadInput, Failure};

/// The residual under which a shaper counts as good enough (%), drawn as the
/// maps' contour.
pub(crate) const TOLERANCE_PCT: f64 = 5.0;

/// A map's or a recommendation's refusal, its setting named by its flag.
fn said(e: workflow::robustness::MapError) -> Failure {
    match e {
        workflow::robustness::MapError::Setting(s) => BadInput(s.said_as(BadSetting::flag)),
        workflow::robustness::MapError::Failed(m) => BadInput(m),
    }
    .into()
}

pub(crate) fn robustness_cmd(
    a: &RobustnessArgs,
    scene: &Scene,
    o: &Overrides,
) -> Result<(), Failure> {
    let (nx, ny) = a.grid;
    let (mut doc, _) = SceneDoc::open(&a.scene)?;
    let edits = Edit::from_set_pairs(&o.set);
    if !edits.is_empty() {
        doc.apply(&edits)
            .map_err(|e| BadInput(format!("--set {e}")))?;
    }
    let start = std::time::Instant::now();
    let map = workflow::robustness::map(&doc, scene, &a.shapers, [&a.x, &a.y], a.grid, &|_, _| {})
        .map_err(said)?;
    let secs = start.elapsed().as_secs_f64();
    if let Some(p) = &a.csv {
        write_csv(&map, p).with_context(|| format!("cannot write {}", p.display()))?;
    }
    if let Some(p) = &a.png {
        beamlab::plot::heatmap::robustness_png(&map, TOLERANCE_PCT, p)
            .with_context(|| format!("cannot write {}", p.display()))?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&map)?);
        return Ok(());
    }
    println!(
        "{}: {} x {} grid of {} ({} .. {}) by {} ({} .. {}), {} ({:.2} s)",
        scene.name,
        nx,
        ny,
        map.x_key,
        map.x[0],
        map.x[map.x.len() - 1],
        map.y_key,
        map.y[0],
        map.y[map.y.len() - 1],
        map.method,
        secs
    );
    println!(
        "  {:<8} {:>12} {:>12} {:>14}",
        "shaper", "at design %", "worst %", "under 5 %"
    );
    for m in &map.maps {
        let all: Vec<f64> = m.residual_pct.iter().flatten().copied().collect();
        let worst = all.iter().copied().fold(0.0, f64::max);
        let under = all.iter().filter(|v| **v <= TOLERANCE_PCT).count();
        println!(
            "  {:<8} {:>12} {:>12.2} {:>13.0}%",
            m.shaper,
            at_design(&map, m)
                .map(|v| format!("{v:.2}"))
                .unwrap_or_else(|| "-".into()),
            worst,
            100.0 * under as f64 / all.len() as f64
        );
    }
    Ok(())
}

/// The map's value at the grid point nearest the design point, if the
/// design point is inside the grid.
fn at_design(map: &RobustnessMap, m: &beamlab::sim::robustness::ShaperMap) -> Option<f64> {
    let nearest = |v: &[f64], d: f64| -> Option<usize> {
        if d < v[0] || d > v[v.len() - 1] {
            return None;
        }
        (0..v.len()).min_by(|&i, &j| (v[i] - d).abs().total_cmp(&(v[j] - d).abs()))
    };
    let (i, j) = (
        nearest(&map.x, map.design[0])?,
        nearest(&map.y, map.design[1])?,
    );
    Some(m.residual_pct[j][i])
}

fn write_csv(map: &RobustnessMap, path: &std::path::Path) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(f, "shaper,{},{},residual_pct", map.x_key, map.y_key)?;
    for m in &map.maps {
        for (j, row) in m.residual_pct.iter().enumerate() {
            for (i, v) in row.iter().enumerate() {
                writeln!(f, "{},{},{},{v}", m.shaper, map.x[i], map.y[j])?;
            }
        }
    }
    f.flush()
}

/// `beamlab recommend`: every shaper kind, designed for the nominal beam,
/// evaluated over the uncertainty box; ranked by delay among those within
/// the tolerance everywhere.
pub(crate) fn recommend_cmd(
    a: &crate::cli::RecommendArgs,
    scene: &Scene,
    o: &Overrides,
) -> Result<(), Failure> {
    let tol = parse_tolerance_pct(&a.tolerance)?;
    let specs = if a.uncertainty.is_empty() {
        vec![workflow::robustness::DEFAULT_UNCERTAINTY.to_string()]
    } else {
        a.uncertainty.clone()
    };
    let (mut doc, _) = SceneDoc::open(&a.scene)?;
    let edits = Edit::from_set_pairs(&o.set);
    if !edits.is_empty() {
        doc.apply(&edits)
            .map_err(|e| BadInput(format!("--set {e}")))?;
    }
    let (r, _) = workflow::robustness::recommend(
        &doc,
        scene,
        &specs,
        a.points,
        tol,
        a.max_delay,
        &|_, _| {},
    )
    .map_err(said)?;
    let (fastest, most_robust, candidates) = (r.fastest, r.most_robust, r.ranking);
    let export = match (&a.export, &fastest) {
        (None, _) => None,
        (Some(_), None) => {
            return Err(BadInput(format!(
                "--export: no shaper keeps the residual under {tol} % over the whole box; nothing to export"
            ))
            .into());
        }
        (Some(t), Some(kind)) => Some(export_of(scene, kind, t, &a.for_axis)?),
    };
    if let (Some(e), false) = (&export, a.json) {
        print_ranking(&scene.name, &specs, tol, &candidates);
        println!(
            "fastest within {tol} %: {}",
            fastest.as_deref().unwrap_or("")
        );
        print!("{e}");
        return Ok(());
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({
                "tolerance_pct": tol,
                "uncertainty": specs,
                "fastest": fastest,
                "most_robust": most_robust,
                "ranking": candidates,
                "export": export,
            }))?
        );
        return Ok(());
    }
    print_ranking(&scene.name, &specs, tol, &candidates);
    match &fastest {
        Some(f) => println!("fastest within {tol} %: {f}"),
        None => println!("fastest: none keeps the residual under {tol} % over the whole box"),
    }
    if let Some(r) = &most_robust {
        println!("most robust: {r}");
    }
    Ok(())
}

/// The shaper of `kind` designed for the scene's nominal beam (its X axis,
/// mode 1's design point), in the firmware's words `target` asks for.
fn export_of(scene: &Scene, kind: &str, target: &str, for_axis: &str) -> Result<String, Failure> {
    let shaped = beamlab::app::with_shaper_kind(scene, kind).map_err(BadInput)?;
    let analysis = beamlab::sim::Analysis::of(&shaped);
    let bad = |e: beamlab::sim::RunError| Failure::from(BadInput(e.to_string()));
    let points = analysis.design_points(&shaped.shaper).map_err(bad)?;
    let impulses = analysis
        .impulses_for(&shaped, &shaped.shaper)
        .map_err(bad)?;
    let p = points[0]
        .first()
        .ok_or_else(|| BadInput(format!("--export: the {kind} shaper has no design point")))?;
    super::export::shaper_text(
        target,
        kind,
        p.freq_hz,
        p.damping_ratio,
        &impulses[0],
        for_axis,
    )
}

/// `--tolerance`: a residual in % of the unshaped one (a trailing % is
/// allowed), strictly between 0 and 100.
fn parse_tolerance_pct(text: &str) -> Result<f64, Failure> {
    text.trim()
        .trim_end_matches('%')
        .trim()
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite() && *v > 0.0 && *v < 100.0)
        .ok_or_else(|| {
            BadInput(format!(
                "--tolerance {text}: expected a residual in % of unshaped, between 0 and 100"
            ))
            .into()
        })
}

/// The ranking as a table: each shaper's delay, its worst residual over the
/// box, and whether it stays within the tolerance.
fn print_ranking(scene: &str, specs: &[String], tol_pct: f64, candidates: &[Candidate]) {
    println!(
        "{scene}: shapers designed for the nominal beam, residual over {} (tolerance {tol_pct} %)",
        specs.join(" × ")
    );
    println!(
        "  {:<8} {:>9} {:>10}  within",
        "shaper", "delay s", "worst %"
    );
    for c in candidates {
        println!(
            "  {:<8} {:>9.4} {:>10.2}  {}",
            c.shaper,
            c.delay_s,
            c.worst_pct,
            if c.passes { "yes" } else { "no" }
        );
    }
}
