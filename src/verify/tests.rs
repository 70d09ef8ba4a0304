use super::*;

#[test]
fn wilson_intervals_by_hand() {
    // 8 of 8: centre (1 + 1.92/8) / 1.48, half-width 1.96/1.48 × √(3.84/256) = 0.162.
    let (low, high) = wilson_interval(8, 8);
    assert!((low - 0.6756).abs() < 1e-3 && high == 1.0, "{low} {high}");
    let (low, high) = wilson_interval(0, 8);
    assert!(low == 0.0 && (high - 0.3244).abs() < 1e-3, "{low} {high}");
    let (low, high) = wilson_interval(4, 8);
    assert!((low - 0.2152).abs() < 1e-3 && (high - 0.7848).abs() < 1e-3);
    assert_eq!(wilson_interval(0, 0), (0.0, 1.0));
}

#[test]
fn verdicts_split_at_one_half() {
    assert_eq!(verdict_of(wilson_interval(0, 8)), Verdict::Refuted);
    assert_eq!(verdict_of(wilson_interval(1, 8)), Verdict::Refuted);
    assert_eq!(verdict_of(wilson_interval(4, 8)), Verdict::Weak);
    assert_eq!(verdict_of(wilson_interval(8, 8)), Verdict::Confirmed);
    assert_eq!(verdict_of((1.0, 1.0)), Verdict::Confirmed);
    assert_eq!(verdict_of((0.0, 0.0)), Verdict::Refuted);
    assert_eq!(Verdict::Refuted.level(), Level::Error);
    assert!(Level::Error > Level::Warn && Level::Warn > Level::Info);
}

#[test]
fn exact_tails_by_hand() {
    assert!((binomial_cdf(0, 8, 0.5) - 1.0 / 256.0).abs() < 1e-15);
    assert!((binomial_cdf(1, 4, 0.5) - 5.0 / 16.0).abs() < 1e-15);
    assert_eq!(binomial_cdf(4, 4, 0.3), 1.0);
    let (below, above) = one_sided_p_values(2, 4);
    assert!((below - 11.0 / 16.0).abs() < 1e-12 && (above - 11.0 / 16.0).abs() < 1e-12);
    // Clopper-Pearson: 0 of n has upper bound 1 - level^(1/n).
    let (low, high) = clopper_pearson(0, 11, 0.0005);
    assert_eq!(low, 0.0);
    assert!(
        (high - (1.0 - 0.0005f64.powf(1.0 / 11.0))).abs() < 1e-9,
        "{high}"
    );
    let (low, high) = clopper_pearson(11, 11, 0.0005);
    assert!(high == 1.0 && (low - 0.0005f64.powf(1.0 / 11.0)).abs() < 1e-9);
}

#[test]
fn a_grasp_that_never_succeeds_is_refuted_among_100_rows_from_11_episodes() {
    // Bonferroni over 100 rows: each at 0.05 / 100 = 5e-4; 0.5^11 = 4.9e-4 decides,
    // 0.5^10 = 9.8e-4 cannot.
    let level = FAMILY_ALPHA / 100.0;
    assert_eq!(noisy_verdict(0, 11, level), Verdict::Refuted);
    assert_eq!(noisy_verdict(11, 11, level), Verdict::Confirmed);
    assert_eq!(noisy_verdict(0, 10, level), Verdict::Undecided);
    assert_eq!(noisy_verdict(5, 10, level), Verdict::Undecided);
    assert_eq!(noisy_verdict(5, 11, level), Verdict::Weak);
    // The interval agrees with the test: its upper bound is below one half exactly when
    // the count refutes.
    assert!(clopper_pearson(0, 11, level).1 < 0.5);
    assert!(clopper_pearson(1, 11, level).1 >= 0.5);
    assert_eq!(noisy_verdict(1, 11, level), Verdict::Weak);
    // The default K decides a report of 204 rows, not of 205.
    let k = DEFAULT_EPISODES;
    assert_eq!(noisy_verdict(0, k, FAMILY_ALPHA / 204.0), Verdict::Refuted);
    assert_eq!(
        noisy_verdict(0, k, FAMILY_ALPHA / 205.0),
        Verdict::Undecided
    );
    // Three episodes never decide, even alone.
    assert_eq!(noisy_verdict(0, 3, FAMILY_ALPHA), Verdict::Undecided);
    assert_eq!(Verdict::Undecided.level(), Level::Warn);
}

#[test]
fn a_nominal_force_near_the_lift_bound_is_marginal() {
    assert_eq!(nominal_verdict(true, 1.5), Verdict::Confirmed);
    assert_eq!(nominal_verdict(false, 0.5), Verdict::Refuted);
    assert_eq!(nominal_verdict(true, 1.09), Verdict::Marginal);
    assert_eq!(nominal_verdict(false, 0.91), Verdict::Marginal);
    assert_eq!(Verdict::Marginal.level(), Level::Warn);
}

#[test]
fn the_seed_is_never_one_the_knowledge_base_learned_with() {
    let learned = Provenance::Seeds(vec![6, DEFAULT_SEED]);
    assert!(choose_seed(Some(6), &learned, 1).is_err());
    // At noise 0 nothing draws from the seed.
    assert_eq!(choose_seed(Some(6), &learned, 0).unwrap(), 6);
    assert_eq!(choose_seed(Some(7), &learned, 2).unwrap(), 7);
    assert_eq!(choose_seed(None, &learned, 1).unwrap(), DEFAULT_SEED + 1);
    assert_eq!(
        choose_seed(None, &Provenance::Unrecorded, 1).unwrap(),
        DEFAULT_SEED
    );
    assert_ne!(DEFAULT_SEED, 1, "the experiment's default seed");
}
