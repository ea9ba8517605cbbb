//! The methods agree (1e-9) before anything is timed: building the job list
//! runs every check of `mechgen_bench::all_jobs` (and panics on a mismatch).
//! No timing here: timing belongs to `bench-summary` and `cargo bench`.

#[test]
fn every_method_agrees_with_the_generated_code() {
    let jobs = mechgen_bench::all_jobs();
    // Every mechanism of mechanisms/ the suite times is timed by all three
    // methods (the paper's six at least), except those timed by their
    // generated code alone (GENERATED_ONLY: the Cassie leg), which are timed.
    for m in mechgen_bench::GENERATED_ONLY {
        assert!(
            jobs.iter()
                .any(|j| j.mechanism == *m && j.method == "generated"),
            "{m}"
        );
    }
    let benched: Vec<&str> = mechanisms::MECHANISMS
        .iter()
        .copied()
        .filter(|&m| !mechgen_bench::GENERATED_ONLY.contains(&m))
        .filter(|&m| {
            jobs.iter()
                .any(|j| j.mechanism == m && j.method == "generated")
        })
        .collect();
    assert!(benched.len() >= 6, "{benched:?}");
    for m in benched {
        assert!(
            jobs.iter()
                .any(|j| j.mechanism == m && j.method == "dynamic"),
            "{m}"
        );
        assert!(
            jobs.iter()
                .any(|j| j.mechanism == m && j.method == "interpreter"),
            "{m}"
        );
    }
    assert!(
        jobs.iter()
            .filter(|j| j.method == "libm" && j.mechanism != "trig")
            .count()
            == 2,
        "the libm-trigonometry variants (four-bar, Panda) were checked"
    );
    assert_eq!(
        jobs.iter().filter(|j| j.mechanism == "trig").count(),
        9,
        "the sin_cos routines (5 in f64 with the inlined one, 4 in f32) were checked"
    );
    assert_eq!(
        jobs.iter().filter(|j| j.method == "hand-written").count(),
        3,
        "the hand-written baselines (four-bar twice, Panda) agreed to 1e-12"
    );
    assert!(jobs.iter().any(|j| j.method == "k"), "the k comparison ran");
}

#[test]
fn the_platform_family_is_the_general_case_beyond_three_legs() {
    use mechgen_bench::growth::synthetic::{platform_12, platform_3, platform_4};
    assert_eq!((platform_3::N_PASSIVE, platform_3::N_CONSTRAINTS), (6, 6));
    assert_eq!((platform_4::N_PASSIVE, platform_4::N_CONSTRAINTS), (8, 9));
    assert_eq!(
        (platform_12::N_PASSIVE, platform_12::N_CONSTRAINTS),
        (24, 33)
    );
    assert!(platform_12::reduced_jacobian(&platform_12::home::<f64>()).is_ok());
}

#[test]
fn header_counts_parse() {
    let src = "//   reduced_jacobian: 6 add, 8 mul, 1 div, 4 sin_cos, 0 sqrt, 2 atan2 (x)\n";
    let o = mechgen_bench::growth::header_ops(src, "reduced_jacobian").unwrap();
    assert_eq!(
        (o.add, o.mul, o.div, o.sin_cos, o.atan2),
        (6.0, 8.0, 1.0, 4.0, 2.0)
    );
}
