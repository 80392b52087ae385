//! Invalid models and sequences are refused with a typed error naming the field and index:
//! probability rows that do not sum to 1 within 1e-9, entries that are negative, above 1 or
//! not finite, non-positive or non-finite exponential rates, wrong shapes, empty sequences,
//! symbols out of range, ragged or out-of-support observation vectors, impossible sequences,
//! and online filters used with a model of another size. Nothing panics.

use intent_teleop::intent::{
    baum_welch, BaumWelchConfig, Categorical, Exponential, Hmm, HmmError, Location, Memory,
    ObservationError, OnlineForward, OnlineViterbi, TruncatedExponential,
};

fn at(field: &'static str, index: Option<usize>, sub_index: Option<usize>) -> Location {
    Location {
        field,
        index,
        sub_index,
    }
}

fn emission() -> Categorical {
    Categorical::new(&[[0.5, 0.5], [0.1, 0.9]]).unwrap()
}

const A: [[f64; 2]; 2] = [[0.9, 0.1], [0.2, 0.8]];

#[test]
fn probability_rows_must_sum_to_one_within_1e_9() {
    let ok = [[0.9, 0.1 + 5e-10], [0.2, 0.8]];
    assert!(Hmm::new(&[0.5, 0.5], &ok, emission()).is_ok());
    let err = Hmm::new(&[0.5, 0.5], &[[0.9, 0.1], [0.2, 0.8 - 2e-9]], emission()).unwrap_err();
    match err {
        HmmError::RowSum { at: a, sum } => {
            assert_eq!(a, at("transmat", Some(1), None));
            assert!((sum - (1.0 - 2e-9)).abs() < 1e-15);
        }
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("`transmat[1]` sums to"), "{err}");

    let err = Hmm::new(&[0.5, 0.4], &A, emission()).unwrap_err();
    assert!(matches!(err, HmmError::RowSum { at: a, .. } if a == at("startprob", None, None)));

    let err = Categorical::new(&[[0.5, 0.5], [0.3, 0.3]]).unwrap_err();
    assert!(
        matches!(err, HmmError::RowSum { at: a, .. } if a == at("emissionprob", Some(1), None))
    );
}

#[test]
fn probabilities_must_be_finite_and_in_the_unit_interval() {
    let err = Hmm::new(&[0.5, 0.5], &[[1.1, -0.1], [0.2, 0.8]], emission()).unwrap_err();
    match &err {
        HmmError::NotAProbability { at: a, value } => {
            assert_eq!(*a, at("transmat", Some(0), Some(0)));
            assert_eq!(*value, 1.1);
        }
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("`transmat[0][0]` = 1.1"), "{err}");
    let err = Hmm::new(&[1.5, -0.5], &A, emission()).unwrap_err();
    assert!(
        matches!(err, HmmError::NotAProbability { at: a, .. } if a == at("startprob", Some(0), None))
    );
    let err = Categorical::new(&[[0.5, 0.5], [f64::NAN, 1.0]]).unwrap_err();
    assert!(matches!(
        err,
        HmmError::NotAProbability { at: a, value } if a == at("emissionprob", Some(1), Some(0)) && value.is_nan()
    ));
}

#[test]
fn shapes_must_agree() {
    let err = Hmm::new(&[0.5, 0.5], &[[1.0]], emission()).unwrap_err();
    assert!(matches!(
        err,
        HmmError::WrongLength { at: a, expected: 2, got: 1, .. } if a == at("transmat", None, None)
    ));
    let ragged: Vec<Vec<f64>> = vec![vec![0.5, 0.5], vec![1.0]];
    let err = Hmm::new(&[0.5, 0.5], &ragged, emission()).unwrap_err();
    assert!(matches!(
        err,
        HmmError::WrongLength { at: a, expected: 2, got: 1, .. } if a == at("transmat", Some(1), None)
    ));
    let three = Categorical::new(&[[1.0], [1.0], [1.0]]).unwrap();
    let err = Hmm::new(&[0.5, 0.5], &A, three).unwrap_err();
    assert!(matches!(
        err,
        HmmError::WrongLength { at: a, expected: 2, got: 3, .. } if a == at("emissionprob", None, None)
    ));
    let err = Categorical::new(&ragged).unwrap_err();
    assert!(matches!(
        err,
        HmmError::WrongLength { at: a, expected: 2, got: 1, .. } if a == at("emissionprob", Some(1), None)
    ));
    let empty: [[f64; 0]; 0] = [];
    assert!(matches!(
        Hmm::new(&[], &empty, emission()).unwrap_err(),
        HmmError::Empty {
            field: "startprob",
            ..
        }
    ));
    let no_symbols: Vec<Vec<f64>> = vec![vec![], vec![]];
    assert!(matches!(
        Categorical::new(&no_symbols).unwrap_err(),
        HmmError::Empty {
            field: "emissionprob",
            what: "symbol"
        }
    ));
}

#[test]
fn exponential_rates_must_be_finite_and_positive() {
    for bad in [-2.0, 0.0, f64::INFINITY, f64::NAN] {
        let err = Exponential::new(&[[1.0, 2.0], [bad, 3.0]]).unwrap_err();
        match &err {
            HmmError::InvalidParameter { at: a, value, .. } => {
                assert_eq!(*a, at("rates", Some(1), Some(0)));
                assert!(value.is_nan() || *value == bad);
            }
            other => panic!("{bad}: {other:?}"),
        }
        assert!(err.to_string().contains("`rates[1][0]`"), "{err}");
    }
}

#[test]
fn truncated_exponential_rates_may_be_negative_or_zero_but_finite() {
    assert!(TruncatedExponential::new(&[[-3.0, 0.0, 4.0]], 2.0).is_ok());
    let err = TruncatedExponential::new(&[[1.0, f64::NAN]], 2.0).unwrap_err();
    assert!(
        matches!(err, HmmError::InvalidParameter { at: a, .. } if a == at("rates", Some(0), Some(1)))
    );
    for upper in [0.0, -1.0, f64::INFINITY, f64::NAN] {
        let err = TruncatedExponential::new(&[[1.0]], upper).unwrap_err();
        assert!(
            matches!(err, HmmError::InvalidParameter { at: a, .. } if a == at("upper", None, None)),
            "{upper}"
        );
    }
}

#[test]
fn sequences_must_fit_the_model() {
    let hmm = Hmm::new(&[0.5, 0.5], &A, emission()).unwrap();
    let empty: [usize; 0] = [];
    assert_eq!(hmm.log_likelihood(&empty), Err(HmmError::EmptySequence));
    assert_eq!(hmm.viterbi(&empty), Err(HmmError::EmptySequence));
    assert_eq!(hmm.posteriors(&empty), Err(HmmError::EmptySequence));
    let err = hmm.evaluate(&[0usize, 1, 2]).unwrap_err();
    assert_eq!(
        err,
        HmmError::Observation {
            t: 2,
            error: ObservationError::SymbolOutOfRange {
                symbol: 2,
                n_symbols: 2
            }
        }
    );
    assert!(
        err.to_string().starts_with("observation 2: symbol 2"),
        "{err}"
    );

    let rates = [[1.0, 2.0], [3.0, 4.0]];
    let exp = Hmm::new(&[0.5, 0.5], &A, Exponential::new(&rates).unwrap()).unwrap();
    let ragged: Vec<Vec<f64>> = vec![vec![0.1, 0.2], vec![0.3]];
    assert_eq!(
        exp.log_likelihood(&ragged),
        Err(HmmError::Observation {
            t: 1,
            error: ObservationError::Length {
                expected: 2,
                got: 1
            }
        })
    );
    for bad in [-0.5, f64::INFINITY] {
        let err = exp.viterbi(&[[0.1, 0.2], [0.3, bad]]).unwrap_err();
        assert!(
            matches!(
                err,
                HmmError::Observation {
                    t: 1,
                    error: ObservationError::OutOfSupport { dim: 1, .. }
                }
            ),
            "{err:?}"
        );
    }
    let trunc = Hmm::new(
        &[0.5, 0.5],
        &A,
        TruncatedExponential::new(&rates, 2.0).unwrap(),
    )
    .unwrap();
    assert!(matches!(
        trunc.posteriors(&[[0.1, 2.5]]).unwrap_err(),
        HmmError::Observation {
            t: 0,
            error: ObservationError::OutOfSupport { dim: 1, upper, .. }
        } if upper == 2.0
    ));
}

#[test]
fn impossible_sequences_have_zero_likelihood_and_no_path() {
    // State 0 only emits 0, state 1 only emits 1, and state 1 cannot be left or entered.
    let b = Categorical::new(&[[1.0, 0.0], [0.0, 1.0]]).unwrap();
    let hmm = Hmm::new(&[1.0, 0.0], &[[1.0, 0.0], [0.0, 1.0]], b).unwrap();
    let seq = [0usize, 0, 1, 0];
    assert_eq!(hmm.log_likelihood(&seq).unwrap(), f64::NEG_INFINITY);
    assert_eq!(
        hmm.posteriors(&seq),
        Err(HmmError::ZeroProbability { t: 2 })
    );
    assert_eq!(hmm.viterbi(&seq), Err(HmmError::ZeroProbability { t: 2 }));
    assert_eq!(hmm.evaluate(&seq), Err(HmmError::ZeroProbability { t: 2 }));
    // A possible sequence through the zero entries is fine.
    assert_eq!(hmm.viterbi(&[0usize, 0]).unwrap().states, vec![0, 0]);

    // Online, the impossible observation zeroes the probability and the filter keeps going.
    let mut f = OnlineForward::for_model(&hmm, Memory::Full).unwrap();
    let mut v = OnlineViterbi::for_model(&hmm).unwrap();
    for (t, x) in seq.iter().enumerate() {
        f.update(&hmm, x).unwrap();
        v.update(&hmm, x).unwrap();
        let p = f.filtered_probability(0).unwrap();
        assert!((p - 1.0).abs() < 1e-15, "tick {t}: {p}");
    }
    assert_eq!(f.total_log_likelihood(), f64::NEG_INFINITY);
    assert_eq!(f.impossible_since(), Some(2));
    assert_eq!(v.log_prob(), Some(f64::NEG_INFINITY));
    assert_eq!(v.best_state(), Some(0));
}

#[test]
fn online_filters_check_their_model_and_settings() {
    let hmm = Hmm::new(&[0.5, 0.5], &A, emission()).unwrap();
    let three = Hmm::new(
        &[0.2, 0.3, 0.5],
        &[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        Categorical::new(&[[1.0], [1.0], [1.0]]).unwrap(),
    )
    .unwrap();
    let mut f = OnlineForward::for_model(&hmm, Memory::Full).unwrap();
    assert!(matches!(
        f.update(&three, &0),
        Err(HmmError::StateCount {
            expected: 2,
            got: 3,
            ..
        })
    ));
    assert!(matches!(
        f.update(&hmm, &7),
        Err(HmmError::Observation {
            t: 0,
            error: ObservationError::SymbolOutOfRange { symbol: 7, .. }
        })
    ));
    assert!(matches!(
        f.update_log_emissions(&hmm, &[0.0]),
        Err(HmmError::WrongLength { .. })
    ));
    assert!(matches!(
        f.update_log_emissions(&hmm, &[0.0, f64::NAN]),
        Err(HmmError::InvalidLogLikelihood { state: 1, .. })
    ));
    assert_eq!(f.ticks(), 0, "a refused update changes nothing");
    let mut v = OnlineViterbi::for_model(&hmm).unwrap();
    assert!(matches!(
        v.update(&three, &0),
        Err(HmmError::StateCount { .. })
    ));
    assert_eq!(v.best_state(), None);
    for factor in [0.0, -0.5, 1.5, f64::NAN] {
        assert!(matches!(
            OnlineForward::new(2, Memory::Forgetting { factor }),
            Err(HmmError::InvalidParameter { .. })
        ));
    }
    assert!(OnlineForward::new(2, Memory::Window { ticks: 0 }).is_err());
    assert!(OnlineForward::new(0, Memory::Full).is_err());
    assert!(OnlineViterbi::new(0).is_err());
}

#[test]
fn baum_welch_names_the_bad_sequence() {
    let hmm = Hmm::new(&[0.5, 0.5], &A, emission()).unwrap();
    let none: [Vec<usize>; 0] = [];
    let cfg = BaumWelchConfig::default();
    assert_eq!(
        baum_welch(&hmm, &none, &cfg).unwrap_err(),
        HmmError::NoSequences
    );
    let err = baum_welch(&hmm, &[vec![0, 1], vec![], vec![1]], &cfg).unwrap_err();
    assert_eq!(
        err,
        HmmError::InSequence {
            index: 1,
            error: Box::new(HmmError::EmptySequence)
        }
    );
    assert_eq!(err.to_string(), "sequence 1: the sequence is empty");
    let err = baum_welch(&hmm, &[vec![0, 1], vec![0, 5]], &cfg).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("sequence 1: observation 1: symbol 5"),
        "{err}"
    );
    let bad_tol = BaumWelchConfig {
        tol: f64::NAN,
        ..cfg
    };
    assert!(matches!(
        baum_welch(&hmm, &[vec![0]], &bad_tol),
        Err(HmmError::InvalidParameter { .. })
    ));
}
