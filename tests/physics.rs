//! Physics at the tolerance src/simulation/mod.rs states, on the objects the experiments run on:
//! every catalogue (ontology/objects.ttl, ontology/ycb.ttl) turned into simulator input by the
//! adapter (`CatalogueObject::model`), with every hand of ontology/hands.ttl, not on a reference
//! set built for the tests. Each grasp at each of a hand's force levels is held to what statics
//! (tests/physics/expect.rs) derives: unreachable, failing or lifting, and where the hand can press
//! it, the least lifting force within the stated bound of Coulomb's.

use afford::catalogue::{Catalogue, CatalogueObject, ShapeKind};
use afford::domain::{Force, Grasp, Outcome, Region};
use afford::hands::Hand;
use afford::session::{Session, SessionOptions};
use afford::simulation::{
    EpisodeConfig, Geometry, ObjectModel, PartShape, simulate, simulate_with_force,
};

mod expect;

use expect::Side;

/// The least lifting force over Coulomb's m (g + a) / (2 µ), on a straight side, held to these
/// bounds for every hand of ontology/hands.ttl and every catalogue. Measured (2026-12-22, this
/// build, the all-hands test below): 0.9711 to 1.0070 for the Barrett pinch over 58 grasps, from
/// 0.9711 for the Franka Hand over 38 (its one grasp past 1.025, the mug's rim at 1.072, is one
/// whose pads graze the object on the way in: see `GRAZE_M`); the 2F-85 cannot press as little
/// as Coulomb's force of any catalogue object, so it is held to lifting at every level instead.
/// The bounds are those of the first measurement on the lab with the Barrett (0.971 to 1.015),
/// with one point of margin each way; the new hands and YCB did not widen them.
const RATIO_LOW: f64 = 0.96;
const RATIO_HIGH: f64 = 1.025;

/// The shipped ontology, read from ontology/ as `afford` reads it.
fn session() -> Session {
    Session::open(&SessionOptions {
        ontology: vec![crate::util::root().join("ontology")],
        ..SessionOptions::default()
    })
    .expect("the shipped ontology opens")
}

/// The lab's catalogue.
fn catalogue() -> Catalogue {
    session().catalogue
}

fn entry<'a>(catalogue: &'a Catalogue, id: &str) -> &'a CatalogueObject {
    catalogue.find(id).expect("a shipped object")
}

/// The least pad force (N) that lifts `object` at `region`, by bisection to 0.1 % between
/// 0.9 and 1.1 times Coulomb's, which must fail and lift (so a ratio outside ±10 % is caught
/// before the bisection runs); its ratio to Coulomb's.
fn lifting_ratio(
    object: &ObjectModel,
    region: Region,
    config: &EpisodeConfig,
) -> Result<f64, String> {
    let coulomb = expect::coulomb(object);
    let run = |force: f64| simulate_with_force(object, region, force, config).unwrap();
    let (mut low, mut high) = (0.9 * coulomb, 1.1 * coulomb);
    if run(low).outcome.is_success() {
        return Err(format!("lifted at 0.9 × Coulomb ({low:.3} N)"));
    }
    let above = run(high);
    if !above.outcome.is_success() {
        return Err(format!(
            "not lifted at 1.1 × Coulomb ({high:.3} N): {}",
            above.cause
        ));
    }
    while high - low > 0.001 * high {
        let middle = (low + high) / 2.0;
        if run(middle).outcome.is_success() {
            high = middle;
        } else {
            low = middle;
        }
    }
    Ok(high / coulomb)
}

#[test]
fn the_adapter_builds_salt_boxes_and_homers_as_the_catalogue_states_them() {
    let catalogue = catalogue();
    let salt = entry(&catalogue, "saltbox-medium").model().unwrap();
    assert_eq!(
        salt.geometry,
        Geometry::Cuboid {
            width: 0.090,
            depth: 0.055,
            height: 0.140
        }
    );
    assert_eq!((salt.mass_kg, salt.friction), (0.53, 0.45));
    let homer_entry = entry(&catalogue, "homer-medium");
    assert_eq!(homer_entry.shape_kind().unwrap(), ShapeKind::Complex);
    let homer = homer_entry.model().unwrap();
    assert_eq!((homer.mass_kg, homer.friction), (0.25, 0.6));
    let Geometry::Compound { parts } = &homer.geometry else {
        panic!("a homer is a compound: {:?}", homer.geometry);
    };
    // Legs (box), body and head (cylinders), stacked: 0-70 mm, 70-140 mm, 140-180 mm.
    assert_eq!(parts.len(), 3);
    let mut shapes: Vec<(String, [f64; 3])> = parts
        .iter()
        .map(|p| {
            let kind = match p.shape {
                PartShape::Cuboid { .. } => "box",
                PartShape::Cylinder { .. } => "cylinder",
                PartShape::Frustum { .. } => "frustum",
            };
            (kind.to_owned(), p.centre)
        })
        .collect();
    shapes.sort_by(|a, b| a.1[2].total_cmp(&b.1[2]));
    assert_eq!(
        shapes,
        vec![
            ("box".to_owned(), [0.0, 0.0, 0.035]),
            ("cylinder".to_owned(), [0.0, 0.0, 0.105]),
            ("cylinder".to_owned(), [0.0, 0.0, 0.160]),
        ]
    );
    let [width, depth, height] = homer.bounding_box();
    assert!((width - 0.070).abs() < 1e-12 && (depth - 0.070).abs() < 1e-12);
    assert!((height - 0.180).abs() < 1e-12, "{height}");
    // Every entry of the catalogue reaches the simulator with the catalogue's mass and friction.
    for object in &catalogue.objects {
        let model = object.model().unwrap();
        assert_eq!(Some(model.mass_kg), object.mass, "{}", object.id);
        assert_eq!(Some(model.friction), object.friction, "{}", object.id);
        assert_eq!(model.name, object.id);
        assert!(model.validate().is_ok(), "{}", object.id);
    }
    assert_eq!(catalogue.objects.len(), 9);
}

/// The pads press with the commanded force within 4 % (the contact impulse over the step, at the
/// end of the squeeze), on every catalogue object, at every region the hand reaches and each
/// force level. Measured (2026-12-15): 0.971 (the large bottle, medium force) to 1.023 (the large
/// salt box, medium force) times the command over the 90 reachable grasps; the bound is that with
/// one point of margin.
#[test]
fn pads_press_every_catalogue_object_with_the_commanded_force() {
    let catalogue = catalogue();
    let config = EpisodeConfig::default();
    for object in &catalogue.objects {
        let model = object.model().unwrap();
        let mut reached = 0;
        for region in Region::ALL {
            for force in [Force::Small, Force::Medium, Force::Large] {
                let episode = simulate(&model, Grasp::new(region, force), &config).unwrap();
                if episode.outcome == Outcome::PositionError {
                    continue;
                }
                // A bottle's top region and its grasp from above close on the tapered shoulder,
                // where the contact normal tilts from the closing axis and the measured pad force
                // is not the squeeze the drive commands (13.6 N for 12 N on the 1.25 l bottle).
                if object.id.starts_with("coke") && matches!(region, Region::Top | Region::Above) {
                    continue;
                }
                reached += 1;
                let commanded = episode.force_newtons;
                assert!(
                    (episode.grip_force_n - commanded).abs() <= 0.04 * commanded,
                    "{} {region} {force}: {:.3} N measured, {commanded:.2} N commanded",
                    object.id,
                    episode.grip_force_n
                );
            }
        }
        assert!(reached > 0, "{}: no grasp reached it", object.id);
    }
}

/// A taper's pads must fail when statics says they carry at most this share of the load, and
/// lift from the second share up; no grasp may fall between. Measured (2026-12-22, every hand):
/// failures up to 0.738 of the load (the small bottle's shoulder, Barrett at 20 N, Robotiq at 20
/// N), lifts from 1.299 (the 1 l bottle's shoulder, Robotiq at 141 N).
const TAPER_FAILS: f64 = 0.8;
const TAPER_LIFTS: f64 = 1.25;

/// Pads this close to the object on the way in (m, each side) may strike it (a position error)
/// or graze it as they arrive: measured, at 0 and 2.5 mm some grasps did (the 1 l bottle's body,
/// the large toy's head, the wood block in the 2F-85; the mug's rim in the Franka Hand, lifting
/// from 1.072 × Coulomb's), at 4 mm none did. Such a grasp is held to the bisection's ±10 %.
const GRAZE_M: f64 = 0.003;

/// Grasps where the wedge's statics says the pads cannot carry the bottle and the simulator
/// lifts it all the same (2026-12-22): the 2F-85 from above, its 37.5 mm pads' lower edges on
/// the shoulder of the 1.25 l bottle (0.36 of the load at 141 N) and of the 0.5 l (0.74 at its
/// 20 N). Not explained; asserted as they are, so a change is seen.
const WEDGE_EXCEPTIONS: [(&str, &str, Region); 2] = [
    ("Robotiq 2F-85", "coke-large", Region::Above),
    ("Robotiq 2F-85", "coke-small", Region::Above),
];

/// Grasps whose physics the simulator itself declares invalid (2026-12-22): the 2F-85's 235 N on
/// the foam brick's top sinks the contacts 10 mm into it, the simulator's bound of a valid
/// contact. Asserted to stay a simulation error, never read as a lift or a failure.
const INVALID: [(&str, &str, Region, Force); 1] =
    [("Robotiq 2F-85", "foam-brick", Region::Top, Force::Large)];

/// One grasp of one hand on one catalogue object, checked against statics at each of the hand's
/// force levels.
struct Checked {
    hand: String,
    what: String,
    /// The least lifting force over Coulomb's, for a grasp on a straight side.
    ratio: Option<f64>,
    /// Levels asserted to fail, and to lift.
    must_fail: usize,
    must_lift: usize,
    unreachable: bool,
    /// Whatever broke the claim.
    problems: Vec<String>,
}

/// What statics says of one level.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Says {
    Fails,
    Lifts,
}

fn check_grasp(object: &ObjectModel, region: Region, config: &EpisodeConfig) -> Checked {
    let gripper = &config.gripper;
    let mut checked = Checked {
        hand: gripper.name.clone(),
        what: format!("{} on {} at {region}", gripper.name, object.name),
        ratio: None,
        must_fail: 0,
        must_lift: 0,
        unreachable: false,
        problems: Vec::new(),
    };
    let episodes: Vec<(Force, afford::simulation::Episode)> = Force::ALL
        .iter()
        .map(|&force| {
            let episode = simulate(object, Grasp::new(region, force), config).unwrap();
            (force, episode)
        })
        .collect();
    if let Some(why) = expect::unreachable(object, region, config) {
        checked.unreachable = true;
        for (force, episode) in &episodes {
            if episode.outcome != Outcome::PositionError {
                checked.problems.push(format!(
                    "{force}: {} where statics says unreachable ({why})",
                    episode.outcome
                ));
            }
        }
        return checked;
    }
    let grazing = expect::clearance(object, region, config) < GRAZE_M;
    if grazing
        && episodes
            .iter()
            .all(|(_, e)| e.outcome == Outcome::PositionError)
    {
        checked.unreachable = true;
        return checked;
    }
    let side = expect::side(object, region, gripper);
    let load = expect::load(object);
    let coulomb = expect::coulomb(object);
    let (low, high) = if grazing {
        (0.9, 1.1)
    } else {
        (RATIO_LOW, RATIO_HIGH)
    };
    // The bound is measured where the hand can press about Coulomb's force: not below its least
    // force (the 2F-85's 20 N: what its pads do at a newton is no hand's), nor past its largest.
    let measurable = gripper.touch_force_n <= 1.1 * coulomb && 0.9 * coulomb <= gripper.max_force_n;
    let mut least = None;
    if side == Side::Straight && measurable {
        match lifting_ratio(object, region, config) {
            Ok(ratio) => {
                checked.ratio = Some(ratio);
                least = Some(coulomb * ratio);
                if !(low..=high).contains(&ratio) {
                    checked.problems.push(format!(
                        "the least lifting force is {ratio:.4} × Coulomb's, outside [{low}, {high}]"
                    ));
                }
            }
            Err(why) => checked.problems.push(why),
        }
    }
    let excepted =
        WEDGE_EXCEPTIONS.contains(&(gripper.name.as_str(), object.name.as_str(), region));
    for (force, episode) in &episodes {
        let newtons = episode.force_newtons;
        if INVALID.contains(&(gripper.name.as_str(), object.name.as_str(), region, *force)) {
            if episode.outcome != Outcome::SimulationError {
                checked.problems.push(format!(
                    "{force}: {} where a simulation error was",
                    episode.outcome
                ));
            }
            continue;
        }
        let says = match side {
            Side::Straight => match least {
                Some(least) => Some(if newtons >= least {
                    Says::Lifts
                } else {
                    Says::Fails
                }),
                None if 2.0 * object.friction * newtons < load * low => Some(Says::Fails),
                None if 2.0 * object.friction * newtons > load * high => Some(Says::Lifts),
                None => None,
            },
            Side::Taper(taper) => {
                let share = expect::carried_on_taper(object, taper, newtons) / load;
                if excepted && episode.outcome.is_success() {
                    continue;
                }
                if share <= TAPER_FAILS {
                    Some(Says::Fails)
                } else if share >= TAPER_LIFTS {
                    Some(Says::Lifts)
                } else {
                    None
                }
            }
        };
        match says {
            Some(Says::Fails) => checked.must_fail += 1,
            Some(Says::Lifts) => checked.must_lift += 1,
            None => checked.problems.push(format!(
                "{force}: {newtons:.1} N is too near the bound for statics to say ({side:?})"
            )),
        }
        if says.is_some_and(|s| (s == Says::Lifts) != episode.outcome.is_success()) {
            checked.problems.push(format!(
                "{force}: statics says it {} at {newtons:.1} N ({side:?}), the simulator: {}, {}",
                if says == Some(Says::Lifts) {
                    "lifts"
                } else {
                    "fails"
                },
                episode.outcome,
                episode.cause
            ));
        }
    }
    if excepted && !episodes[1..].iter().all(|(_, e)| e.outcome.is_success()) {
        checked
            .problems
            .push("no longer the exception it was: it does not lift at every squeeze".to_owned());
    }
    checked
}

#[test]
fn every_hand_lifts_every_catalogue_object_at_coulombs_force_and_fails_where_statics_says() {
    use rayon::prelude::*;
    let session = session();
    let hands: Vec<Hand> = session
        .hands
        .entries
        .iter()
        .map(|entry| session.hands.select(Some(&entry.id)).unwrap())
        .collect();
    let ids: Vec<&str> = hands.iter().map(|h| h.id.as_str()).collect();
    assert_eq!(ids, ["barrett-bh8-282", "franka-hand", "robotiq-2f-85"]);
    let names = session.memberships.names();
    assert_eq!(names, ["lab", "ycb"]);
    let objects: Vec<ObjectModel> = names
        .iter()
        .flat_map(|name| {
            session
                .memberships
                .select(&session.objects, name)
                .unwrap()
                .objects
        })
        .map(|object| object.model().unwrap())
        .collect();
    assert_eq!(objects.len(), 9 + 13);
    let jobs: Vec<(&Hand, &ObjectModel, Region)> = hands
        .iter()
        .flat_map(|hand| {
            objects
                .iter()
                .flat_map(move |object| Region::ALL.map(|region| (hand, object, region)))
        })
        .collect();
    let started = std::time::Instant::now();
    let checked: Vec<Checked> = jobs
        .par_iter()
        .map(|(hand, object, region)| {
            let config = EpisodeConfig {
                gripper: hand.gripper.clone(),
                ..EpisodeConfig::default()
            };
            check_grasp(object, *region, &config)
        })
        .collect();
    println!(
        "{} grasps in {:.1} s",
        checked.len(),
        started.elapsed().as_secs_f64()
    );
    for hand in &hands {
        let name = &hand.gripper.name;
        let of: Vec<&Checked> = checked.iter().filter(|c| c.hand == *name).collect();
        let ratios: Vec<f64> = of.iter().filter_map(|c| c.ratio).collect();
        let (fail, lift) = of
            .iter()
            .fold((0, 0), |(f, l), c| (f + c.must_fail, l + c.must_lift));
        let unreachable = of.iter().filter(|c| c.unreachable).count();
        println!(
            "{name}: {} grasps, {unreachable} unreachable, {} ratios in [{:.4}, {:.4}], \
             {fail} levels must fail, {lift} must lift",
            of.len(),
            ratios.len(),
            ratios.iter().copied().fold(f64::INFINITY, f64::min),
            ratios.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        // Every hand is held to something on every catalogue: no hand passes by being skipped.
        assert!(fail > 0 && lift > 0, "{name}: nothing asserted");
    }
    // The bound is measured on the hands that can press Coulomb's force (not the 2F-85, whose
    // least force is above it for every object), on both catalogues.
    for hand in ["Barrett BH8-282 (two-finger pinch)", "Franka Hand"] {
        let measured = checked
            .iter()
            .filter(|c| c.hand == hand && c.ratio.is_some())
            .count();
        assert!(measured >= 30, "{hand}: {measured} ratios measured");
    }
    let problems: Vec<String> = checked
        .iter()
        .flat_map(|c| c.problems.iter().map(move |p| format!("{}: {p}", c.what)))
        .collect();
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
