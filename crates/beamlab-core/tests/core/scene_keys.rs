//! The scene schema (`scene::schema`) against what it describes: the file's
//! serde types (read here from their source, so a key added there and not
//! here fails), the loader's defaults (a scene that leaves a key out gets
//! the schema's value), the loader's refusals (they quote the schema), and
//! docs/guide/scene-reference.md (made from the schema, kept current).

use std::collections::BTreeSet;

use beamlab_core::scene::schema::{self, Fallback, Form, KEYS};

/// The serde fields of src/scene/file.rs as dotted keys: each struct's (and
/// the material's table variant's) fields under the table it is read from.
fn file_keys() -> BTreeSet<String> {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/src/scene/file.rs")).unwrap();
    let prefix = |name: &str| -> Option<&'static str> {
        Some(match name {
            "SceneFile" => "",
            "BeamFile" => "beam.",
            "SectionFile" => "beam.section.",
            "MaterialFile" => "beam.material.",
            "DampingFile" => "beam.damping.",
            "RayleighFile" => "beam.damping.rayleigh.",
            "InitialFile" => "beam.initial.",
            "HubFile" => "hub.",
            "ServoFile" => "hub.servo.",
            "ControllerFile" => "hub.controller.",
            "DisturbanceFile" => "disturbance.",
            "ModelFile" => "model.",
            "MotionFile" => "motion.",
            "ShaperFile" => "shaper.",
            "SimFile" => "sim.",
            "ViewFile" => "view.",
            _ => return None,
        })
    };
    let mut keys = BTreeSet::new();
    let mut current: Option<&str> = None;
    for line in text.lines() {
        let t = line.trim();
        if let Some(rest) = t
            .strip_prefix("pub struct ")
            .or_else(|| t.strip_prefix("pub enum "))
        {
            let name = rest.split([' ', '{']).next().unwrap();
            current = prefix(name);
            assert!(
                current.is_some(),
                "file.rs has {name}: give it a table here"
            );
            continue;
        }
        if line.starts_with('}') {
            current = None;
        }
        let Some(p) = current else { continue };
        // a field: `pub name: Type,` (a struct) or `name: Type,` (the
        // material's table variant)
        let field = t.strip_prefix("pub ").unwrap_or(t);
        if let Some((name, ty)) = field.split_once(": ")
            && name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
            && !name.is_empty()
        {
            // a field holding another table is that table, not a key
            if !ty.contains("File") || ty.contains("MaterialFile") || ty.contains("DisturbanceFile")
            {
                keys.insert(format!("{p}{name}"));
            }
        }
    }
    keys
}

#[test]
fn the_schema_names_every_key_of_the_file_and_no_other() {
    let in_file = file_keys();
    assert!(
        in_file.len() > 80,
        "{} keys read from file.rs",
        in_file.len()
    );
    let in_schema: BTreeSet<String> = KEYS
        .iter()
        .filter(|k| k.form != Form::Table || in_file.contains(k.key))
        .map(|k| k.key.to_string())
        .collect();
    let missing: Vec<_> = in_file.difference(&in_schema).collect();
    let extra: Vec<_> = in_schema.difference(&in_file).collect();
    assert!(missing.is_empty(), "keys the schema lacks: {missing:?}");
    assert!(extra.is_empty(), "keys the file does not read: {extra:?}");
    // one entry each, every entry documented
    let mut seen = BTreeSet::new();
    for k in KEYS {
        assert!(seen.insert(k.key), "{} twice", k.key);
        assert!(k.doc.len() > 8, "{} has no documentation", k.key);
    }
}

#[test]
fn a_scene_that_leaves_a_key_out_gets_the_schemas_default() {
    // the smallest scene: every key left out
    let scene = beamlab_core::scene::load_str("", "empty.toml", &[]).unwrap();
    let p = &scene.params;
    let d = schema::default_number;
    for (key, used) in [
        ("beam.length", p.beam.length_m),
        ("beam.linear_density", p.beam.linear_density_kg_m),
        ("beam.ei_x", p.beam.ei_x_n_m2),
        ("beam.tip_mass", p.beam.tip_mass_kg),
        ("beam.modes", p.beam.modes as f64),
        ("hub.mass", p.hub.mass_x_kg),
        ("sim.duration", scene.duration_s),
        ("sim.dt", scene.dt_s),
        ("view.exaggeration", scene.view.exaggeration),
        ("beam.freq_error", scene.freq_error),
    ] {
        assert_eq!(used, d(key), "{key}");
    }
    let beamlab_core::model::Damping::Ratio(z) = p.beam.damping else {
        panic!("one ratio by default");
    };
    assert_eq!(z, d("beam.damping.ratio"));
    // the controller's defaults, on a force-driven hub under LQR
    let lqr = beamlab_core::scene::load_str(
        "[hub]\ndrive = \"force\"\nservo = { kp = 2000.0, kd = 80.0 }\n[hub.controller]\nkind = \"lqr\"\nobserver = \"kalman\"\n",
        "lqr.toml",
        &[],
    )
    .unwrap();
    let beamlab_core::model::Drive::Force { servo: Some(s) } = lqr.params.hub.drive else {
        panic!("a servo");
    };
    let (w, o) = (s.lqr.unwrap(), s.observer.unwrap());
    assert_eq!(w.hub_per_m2, d("hub.controller.q_hub"));
    assert_eq!(w.beam_per_j, d("hub.controller.q_beam"));
    assert_eq!(w.force_per_n2, d("hub.controller.r_force"));
    assert_eq!(o.force_noise_n_per_rt_hz, d("hub.controller.force_noise"));
    assert_eq!(o.hub_noise_m_per_rt_hz, d("hub.controller.hub_noise"));
    assert_eq!(o.seed as f64, d("hub.controller.seed"));
}

#[test]
fn every_default_a_resolver_reads_is_the_tables_and_is_of_its_keys_form() {
    for k in KEYS {
        let Fallback::Is(v) = k.default else {
            continue;
        };
        match k.form {
            Form::Integer => assert!(v.parse::<i64>().is_ok(), "{}: {v}", k.key),
            Form::Choice(words) => assert!(
                words.contains(&v.trim_matches('"')) && v.starts_with('"'),
                "{}: {v} is not one of {words:?}",
                k.key
            ),
            Form::Number => assert!(v.parse::<f64>().is_ok_and(f64::is_finite), "{}", k.key),
            _ => {}
        }
    }
    // the words and integers left out of an empty scene are the table's
    let scene = beamlab_core::scene::load_str("", "empty.toml", &[]).unwrap();
    assert_eq!(
        scene.params.beam.modes as i64,
        schema::int_or_default("beam.modes", None)
    );
    assert_eq!(schema::int_or_default("beam.modes", Some(3)), 3);
    assert_eq!(schema::word_or_default("shaper.kind", None), "none");
    assert_eq!(schema::word_or_default("model.kind", None), "planar");
    assert_eq!(schema::word_or_default("motion.kind", Some("move")), "move");
    assert_eq!(
        schema::int_or_default("model.segments", None),
        beamlab_core::model::params::DEFAULT_SEGMENTS as i64,
        "the exact model's own default is the table's"
    );
    assert!(scene.shaper.kind.is_none());
}

#[test]
fn a_refusal_says_what_the_schema_allows() {
    for (set, key) in [
        ("beam.length=1e-30", "beam.length"),
        ("sim.dt=-1", "sim.dt"),
        ("hub.mass=0", "hub.mass"),
        ("motion.start=-2", "motion.start"),
    ] {
        let e = beamlab_core::scene::load_str("", "empty.toml", &[set.to_string()])
            .unwrap_err()
            .to_string();
        let allowed = schema::key(key).unwrap().allowed();
        assert!(
            e.contains(key) && e.contains(&allowed),
            "{set}: {e} (the schema: {allowed})"
        );
    }
}

#[test]
fn the_reference_in_docs_is_the_schemas() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/guide/scene-reference.md"
    );
    let written = std::fs::read_to_string(path).unwrap();
    assert!(
        written == schema::markdown(),
        "docs/guide/scene-reference.md is out of date: run `cargo run -- keys --markdown > docs/guide/scene-reference.md`"
    );
    // and every key with a default of its own says it
    for k in KEYS {
        if let Fallback::Is(v) = k.default {
            assert!(written.contains(&format!("| `{}` |", k.key)) && written.contains(v));
        }
    }
}

#[test]
fn each_motion_keys_where_names_the_kinds_the_loader_takes_it_for() {
    let quoted_kinds = |text: &str| -> BTreeSet<String> {
        text.split('"')
            .skip(1)
            .step_by(2)
            .filter(|w| schema::MOTION_KINDS.contains(w))
            .map(str::to_string)
            .collect()
    };
    for k in KEYS.iter().filter(|k| k.key.starts_with("motion.")) {
        let name = &k.key["motion.".len()..];
        if name == "kind" {
            continue;
        }
        let takes: BTreeSet<String> = schema::MOTION_KEYS
            .iter()
            .filter(|(_, keys)| keys.contains(&name))
            .map(|(kind, _)| kind.to_string())
            .collect();
        assert!(!takes.is_empty(), "{}: no kind takes it", k.key);
        let everywhere = takes.len() == schema::MOTION_KINDS.len();
        let named = quoted_kinds(k.only);
        if everywhere {
            assert!(
                k.only.is_empty(),
                "{}: every kind takes it, its where says {:?}",
                k.key,
                k.only
            );
        } else {
            assert_eq!(named, takes, "{}: its where says {:?}", k.key, k.only);
        }
    }
    // and the loader refuses a key of another kind, naming the kind's keys
    for (kind, keys) in schema::MOTION_KEYS {
        let other = schema::MOTION_KEYS
            .iter()
            .flat_map(|(_, k)| k.iter())
            .find(|k| !keys.contains(k))
            .expect("a key this kind does not take");
        // a value of the key's own form: its default or example
        let key = KEYS
            .iter()
            .find(|k| k.key == format!("motion.{other}"))
            .expect("in the schema");
        let value = match (key.default, key.form) {
            (Fallback::Is(v) | Fallback::Required(v), _) => v,
            (_, Form::List) => "[0.1, 0.0]",
            _ => "1.0",
        };
        let text =
            format!("[beam]\nlength = 0.5\n[motion]\nkind = \"{kind}\"\n{other} = {value}\n");
        let err = beamlab_core::scene::load_str(&text, "t.toml", &[])
            .err()
            .unwrap_or_else(|| panic!("{kind} took motion.{other}"))
            .to_string();
        assert!(err.contains(&format!("motion.{other}")), "{err}");
        assert!(err.contains(&format!("only {}", keys.join(", "))), "{err}");
    }
}

#[test]
fn the_shaper_options_refuse_what_the_schema_refuses_and_take_its_edges() {
    let load = |shaper: &str| {
        let text = format!("[beam]\nlength = 0.5\n[shaper]\n{shaper}\n");
        beamlab_core::scene::load_str(&text, "t.toml", &[]).map_err(|e| e.to_string())
    };
    for (given, key) in [
        ("kind = \"ei\"\ntolerance = 0.3", "shaper.tolerance"),
        ("kind = \"ei\"\ntolerance = 0.0", "shaper.tolerance"),
        ("kind = \"sna\"\nnegative = 2.5", "shaper.negative"),
        ("kind = \"zv\"\nrounding = 0.2", "shaper.rounding"),
        ("kind = \"zvdn\"\norder = 9", "shaper.order"),
    ] {
        let err = load(given).expect_err(given);
        let allowed = schema::key(key).expect("in the schema").allowed();
        assert!(
            err.contains(key) && err.contains(&allowed),
            "{given}: {err}"
        );
        assert!(
            err.starts_with("t.toml:"),
            "{given}: no file and line in {err}"
        );
    }
    for edge in [
        "kind = \"ei\"\ntolerance = 0.2",
        "kind = \"sna\"\nnegative = 2.0",
        "kind = \"zv\"\nrounding = 0.1",
        "kind = \"zvdn\"\norder = 0",
    ] {
        load(edge).unwrap_or_else(|e| panic!("{edge}: {e}"));
    }
}

#[test]
fn every_model_parameter_and_motion_field_has_one_scene_key() {
    use beamlab_core::model::Param;
    use beamlab_core::motion::MotionField;
    use beamlab_core::scene::param_keys::{model_key, motion_key, param_of_key};
    let mut seen = BTreeSet::new();
    for p in Param::ALL {
        let key = model_key(p);
        assert!(
            schema::key(key).is_some(),
            "{p:?} → {key}: not in the schema"
        );
        assert!(seen.insert(key), "{key} named twice");
        assert_eq!(param_of_key(key), Some(p));
    }
    for f in MotionField::ALL {
        match motion_key(f) {
            Some(key) => {
                assert!(
                    schema::key(key).is_some(),
                    "{f:?} → {key}: not in the schema"
                );
                assert!(seen.insert(key), "{key} named twice");
            }
            None => assert_eq!(f, MotionField::Samples),
        }
    }
}

#[test]
fn a_model_refusal_lands_at_the_key_it_concerns() {
    // The model names the parameter (`Param::Nonlinear`); the scene places it.
    let text = "[model]\nkind = \"planar\"\nnonlinear = true\n";
    let e = beamlab_core::scene::load_str(text, "planar.toml", &[])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("planar.toml:3") && e.contains("model.nonlinear") && e.contains("spatial"),
        "{e}"
    );
    // A motion refusal likewise (`MotionField::Laps`).
    let text = "[motion]\nkind = \"circle\"\nradius = 0.1\nduration = 2.0\nlaps = 5000\n";
    let e = beamlab_core::scene::load_str(text, "laps.toml", &[])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("laps.toml:5") && e.contains("motion.laps"),
        "{e}"
    );
}

#[test]
fn a_context_unit_is_one_the_keys_reference_lists() {
    for (key, context, unit) in schema::CONTEXT_UNITS {
        let k = schema::key(key).unwrap_or_else(|| panic!("{key}: not in the schema"));
        assert!(
            k.unit.contains(&format!("{unit} ({context}")) || k.unit.contains(unit),
            "{key} in {context}: {unit} is not in its unit text {:?}",
            k.unit
        );
        assert_eq!(schema::unit_in(key, context), *unit);
    }
    // a key without context units answers its own
    assert_eq!(schema::unit_in("beam.length", "anything"), "m");
}

#[test]
fn switching_to_each_motion_kind_starts_a_scene_the_loader_takes() {
    use beamlab_core::scene::presets::{motion_start, motion_switch};
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/seed-1d-beam.toml"
    ))
    .unwrap();
    for kind in schema::MOTION_KINDS {
        assert!(
            schema::MOTION_STARTS.iter().any(|(k, _)| k == kind),
            "{kind}: no starting keys"
        );
        let takes = schema::motion_keys(kind).unwrap();
        for (key, value) in motion_start(kind) {
            let short = key.trim_start_matches("motion.");
            assert!(
                takes.contains(&short),
                "{kind} starts {key}, which it does not take"
            );
            assert!(!value.is_empty(), "{kind}: {key} starts empty");
        }
        let mut doc = beamlab_core::scene::edit::SceneDoc::new(base.clone(), None);
        let scene = doc
            .apply(&motion_switch(kind, 0.0))
            .unwrap_or_else(|e| panic!("{kind}: {e}"));
        assert_eq!(scene_kind(&scene.motion), *kind);
    }
    // a key the kind leaves to the schema starts at the schema's value
    let start = motion_start("path");
    let v = start
        .iter()
        .find(|(k, _)| k == "motion.max_velocity")
        .unwrap();
    assert_eq!(Some(v.1.as_str()), schema::starter("motion.max_velocity"));
}

/// The motion kind's name of a resolved motion.
fn scene_kind(m: &beamlab_core::motion::MotionSpec) -> &'static str {
    use beamlab_core::motion::{CurveShape, MotionSpec::*, Signal};
    match m {
        Hold { .. } => "hold",
        Move { .. } => "move",
        Path { .. } => "path",
        Drawn { .. } => "drawn",
        Curve {
            shape: CurveShape::Circle { .. },
            ..
        } => "circle",
        Curve { .. } => "figure8",
        Excitation {
            signal: Signal::Chirp { .. },
            ..
        } => "chirp",
        Excitation { .. } => "multisine",
    }
}
