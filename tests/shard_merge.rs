//! Merging shard files gives back, byte for byte, the file of an unsharded run: rows grouped by
//! trial id, in id order, one header; and inputs that cannot come from shards of one study
//! (different headers, a trial in two shards, rows out of order, a cut last line) are errors.

use std::io::Cursor;

use intent_teleop::study::merge::{merge_csv, MergeError};

fn whole(trials: u64) -> String {
    let mut s = String::from("trial_id,tick,value\n");
    for id in 0..trials {
        for tick in 0..(id % 4 + 1) {
            s.push_str(&format!("{id},{tick},{}\n", id * 10 + tick));
        }
    }
    s
}

fn shard(text: &str, i: u64, n: u64) -> String {
    let mut lines = text.lines();
    let mut s = format!("{}\n", lines.next().unwrap());
    for l in lines {
        let id: u64 = l.split(',').next().unwrap().parse().unwrap();
        if id % n == i {
            s.push_str(l);
            s.push('\n');
        }
    }
    s
}

fn merge(parts: &[String]) -> Result<String, MergeError> {
    let inputs: Vec<Cursor<&[u8]>> = parts.iter().map(|p| Cursor::new(p.as_bytes())).collect();
    let mut out = Vec::new();
    merge_csv(inputs, &mut out)?;
    Ok(String::from_utf8(out).unwrap())
}

#[test]
fn shards_merge_back_into_the_unsharded_file() {
    let text = whole(37);
    for n in 1..=6 {
        let parts: Vec<String> = (0..n).map(|i| shard(&text, i, n)).collect();
        assert_eq!(merge(&parts).unwrap(), text, "{n} shards");
        // The order of the inputs does not matter.
        let mut rev = parts.clone();
        rev.reverse();
        assert_eq!(merge(&rev).unwrap(), text);
    }
}

#[test]
fn inconsistent_inputs_are_errors() {
    let text = whole(10);
    let a = shard(&text, 0, 2);
    let b = shard(&text, 1, 2);
    let other = b.replacen("trial_id,tick,value", "trial_id,tick,other", 1);
    assert!(matches!(
        merge(&[a.clone(), other]),
        Err(MergeError::Header { input: 1, .. })
    ));
    assert!(matches!(
        merge(&[a.clone(), a.clone()]),
        Err(MergeError::Duplicate { id: 0, .. })
    ));
    let cut = &b[..b.len() - 3];
    assert!(matches!(
        merge(&[a.clone(), cut.to_string()]),
        Err(MergeError::Row { input: 1, .. })
    ));
    let swapped = "trial_id,tick,value\n5,0,1\n3,0,1\n".to_string();
    let err = merge(&[swapped]).unwrap_err().to_string();
    assert!(err.contains("not in id order"), "{err}");
    let junk = "trial_id,tick,value\nx,0,1\n".to_string();
    assert!(merge(&[junk])
        .unwrap_err()
        .to_string()
        .contains("not a trial id"));
}
