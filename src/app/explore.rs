//! The Explore feature, as one unit (`app::feature`): its window's state,
//! its maps computed on a worker thread from the nominal scene (the text
//! with the true-beam keys taken out), recomputed when that scene or the
//! box changes, and its picks applied as the true-beam keys
//! (`beam.freq_error`, `beam.true_tip_mass`), so the run shows the picked
//! beam ringing under the shaper designed for the nominal one.

use std::sync::mpsc::{Receiver, channel};

use super::feature::{Acts, Feature, Host, Place, Request};
use crate::scene::Scene;
use crate::scene::edit::{Edit, SceneDoc};
use crate::sim::robustness::{FREQ_ERROR, MapAxis};
use crate::ui::action::Action;
use crate::ui::action::ExploreAction;
use crate::ui::explore_panel::{ExploreMaps, ExplorePanel};

/// The keys that make the run's beam differ from the designed-for one.
const TRUTH_KEYS: [&str; 2] = ["beam.freq_error", "beam.true_tip_mass"];

/// The Explore feature: the window's state and its computation.
#[derive(Default)]
pub struct Explore {
    /// What the window shows and the user set.
    pub panel: ExplorePanel,
    /// The computation under way.
    work: ExploreWork,
}

impl Acts for Explore {
    type Action = ExploreAction;

    fn act(&mut self, action: ExploreAction, _: &Host) -> Vec<Request> {
        match action {
            ExploreAction::Toggle => {
                self.panel.open = !self.panel.open;
                Vec::new()
            }
            ExploreAction::Pick(at) => {
                let (edits, said) = pick_edits(&self.panel, at);
                vec![Request::Edits { edits, said }]
            }
            ExploreAction::Use(kind) => vec![Request::Edits {
                edits: vec![Edit::set("shaper.kind", format!("\"{kind}\""))],
                said: format!("shaper applied: {kind}"),
            }],
        }
    }
}

impl Feature for Explore {
    fn place(&self) -> Place {
        Place::Window
    }

    fn update(&mut self, host: &Host, block: bool) -> Vec<Request> {
        self.work
            .update(&mut self.panel, host.doc, host.scene, host.ctx, block);
        Vec::new()
    }

    fn ui(&mut self, ui: &mut egui::Ui, out: &mut Vec<Action>) {
        crate::ui::explore_panel::explore_ui(ui, &mut self.panel, out);
    }

    fn refused(&mut self, why: String) -> Option<String> {
        self.panel.error = Some(why);
        None
    }
}

/// A computation under way, and what the shown maps were computed for.
#[derive(Default)]
struct ExploreWork {
    /// The worker's answer, when one is under way.
    rx: Option<Receiver<Result<ExploreMaps, String>>>,
    /// The nominal text and box of the last computation started.
    started_for: Option<String>,
}

/// The tip-mass axis's top for a scene: the designed-for tip mass plus 15 %
/// of the beam's own mass (about a fifth off mode 1's frequency), rounded
/// up to a round step.
pub fn default_tip_mass_max_kg(scene: &Scene) -> f64 {
    let b = &scene.params.beam;
    let nominal = scene.design_tip_mass_kg.unwrap_or(b.tip_mass_kg);
    let raw = nominal + 0.15 * b.linear_density_kg_m * b.length_m;
    let step = crate::plot::round_step(raw / 3.0);
    (raw / step).ceil() * step
}

/// The nominal scene's text: the scene's with the true-beam keys removed.
fn nominal_text(doc: &SceneDoc) -> Result<String, String> {
    let edits: Vec<Edit> = TRUTH_KEYS.iter().map(|k| Edit::remove(k)).collect();
    doc.edited_text(&edits).map_err(|e| e.to_string())
}

/// Every candidate's map over the panel's box, and the recommendation.
pub fn compute_maps(doc: &SceneDoc, p: &ExplorePanel) -> Result<ExploreMaps, String> {
    let nominal_doc = SceneDoc::new(nominal_text(doc)?, doc.path.clone());
    let nominal = nominal_doc.scene().map_err(|e| e.to_string())?;
    let span = p.freq_span_pct / 100.0;
    let x = MapAxis {
        key: FREQ_ERROR.into(),
        lo: -span,
        hi: span,
        relative: false,
    };
    let y = MapAxis {
        key: "beam.tip_mass".into(),
        lo: 0.0,
        hi: p.tip_mass_max_kg,
        relative: false,
    };
    let (recommendation, map) = crate::sim::robustness::recommend(
        &nominal_doc,
        &nominal,
        [&x, &y],
        p.grid,
        p.tolerance_pct,
        None,
        &|_, _| {},
    )?;
    let map = map.ok_or("no shaper kind can be designed for this beam")?;
    Ok(ExploreMaps {
        x: map.x,
        y: map.y,
        design: [0.0, nominal.params.beam.tip_mass_kg],
        maps: map
            .maps
            .into_iter()
            .map(|m| (m.shaper, m.residual_pct))
            .collect(),
        recommendation,
    })
}

/// The edits that make the picked point `[e, m]` (frequency error, tip mass
/// kg) the run's true beam, and the status line that says so; the design
/// point itself takes the true-beam keys out.
fn pick_edits(p: &ExplorePanel, [e, m]: [f64; 2]) -> (Vec<Edit>, String) {
    let design = p.maps.as_ref().map(|m| m.design);
    let edits: Vec<Edit> = if design == Some([e, m]) {
        TRUTH_KEYS.iter().map(|k| Edit::remove(k)).collect()
    } else {
        vec![
            Edit::set("beam.freq_error", format!("{e:.4}")),
            Edit::set("beam.true_tip_mass", format!("{m:.5}")),
        ]
    };
    let status = format!(
        "true beam: frequencies {:+.1} %, tip mass {m:.4} kg (the shaper stays designed for the nominal beam)",
        100.0 * e
    );
    (edits, status)
}

impl ExploreWork {
    /// The frame's work on the Explore window: the worker's answer taken
    /// (waited for when `block`), and a computation started when the
    /// nominal scene or the box changed.
    fn update(
        &mut self,
        p: &mut ExplorePanel,
        doc: &SceneDoc,
        scene: &Scene,
        repaint: &egui::Context,
        block: bool,
    ) {
        p.truth = [scene.freq_error, scene.params.beam.tip_mass_kg];
        if !p.box_set {
            p.tip_mass_max_kg = default_tip_mass_max_kg(scene);
            p.box_set = true;
        }
        self.take_maps(p, false);
        if p.open {
            self.start_maps(p, doc, repaint);
        }
        if block {
            self.take_maps(p, true);
        }
    }

    /// The worker's answer, if there is one (waiting for it when `block`).
    fn take_maps(&mut self, p: &mut ExplorePanel, block: bool) {
        let Some(rx) = &self.rx else {
            return;
        };
        let answer = if block {
            rx.recv()
                .map_err(|_| "the map computation stopped".to_string())
        } else {
            match rx.try_recv() {
                Ok(a) => Ok(a),
                Err(_) => return,
            }
        };
        self.rx = None;
        p.busy = false;
        match answer.and_then(|a| a) {
            Ok(maps) => {
                p.error = None;
                if !maps.maps.iter().any(|(n, _)| *n == p.shaper) {
                    p.shaper = maps
                        .recommendation
                        .fastest
                        .clone()
                        .unwrap_or_else(|| maps.maps[0].0.clone());
                }
                p.maps = Some(maps);
            }
            Err(e) => p.error = Some(e),
        }
    }

    /// Starts a computation when the nominal scene or the box changed since
    /// the last one, unless one is under way.
    fn start_maps(&mut self, p: &mut ExplorePanel, doc: &SceneDoc, repaint: &egui::Context) {
        if self.rx.is_some() {
            return;
        }
        let Ok(text) = nominal_text(doc) else {
            return;
        };
        let key = format!(
            "{text}\n{} {} {} {:?}",
            p.freq_span_pct, p.tip_mass_max_kg, p.tolerance_pct, p.grid
        );
        if self.started_for.as_ref() == Some(&key) {
            return;
        }
        self.started_for = Some(key);
        let (tx, rx) = channel();
        let (doc, panel) = (doc.clone(), p.clone());
        let repaint = repaint.clone();
        std::thread::spawn(move || {
            let _ = tx.send(compute_maps(&doc, &panel));
            repaint.request_repaint();
        });
        self.rx = Some(rx);
        p.busy = true;
    }
}
