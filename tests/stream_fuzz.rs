//! No input makes a stream reader panic: for every reader, seeded random bytes, random text
//! made of the characters the formats use, the real recordings with random mutations, and the
//! real recordings cut at many offsets all give `Ok` or `Err`, never a panic.

mod common;

use std::panic::{catch_unwind, AssertUnwindSafe};

use common::ros2::{joint_state, mcap, pose_stamped, Layout, Topic};
use intent_teleop::kinematics::Chain;
use intent_teleop::operator::streams::{
    read_joint_csv, read_mcap, read_pose_csv, read_usf, ReadOptions, JOINT_STATE_TYPE,
    POSE_STAMPED_TYPE,
};
use rand::rngs::ChaCha8Rng;
use rand::RngExt;

const RANDOM_CASES: usize = 2000;
const MUTATED_CASES: usize = 2000;
const CUTS: usize = 400;

type Reader<'a> = dyn Fn(&[u8]) -> bool + 'a;

/// Runs the reader on `input`; a panic fails the test with the case's name.
fn run(name: &str, case: &str, reader: &Reader<'_>, input: &[u8]) -> bool {
    match catch_unwind(AssertUnwindSafe(|| reader(input))) {
        Ok(ok) => ok,
        Err(_) => panic!("{name} panicked on {case} ({} bytes)", input.len()),
    }
}

fn random_bytes(rng: &mut ChaCha8Rng) -> Vec<u8> {
    let n = rng.random_range(0..600);
    (0..n).map(|_| rng.random::<u8>()).collect()
}

fn random_text(rng: &mut ChaCha8Rng, header: &str) -> Vec<u8> {
    const ALPHABET: &[u8] = b"0123456789012345678901234567890.,,,,,     \n\n\n-+eE.naifNI\r\t";
    let mut out = Vec::new();
    if rng.random_bool(0.5) {
        out.extend(header.as_bytes());
    }
    let n = rng.random_range(0..800);
    out.extend((0..n).map(|_| ALPHABET[rng.random_range(0..ALPHABET.len())]));
    out
}

/// One to eight random edits: overwrite, flip a bit, insert, delete a range, or copy a range.
fn mutate(rng: &mut ChaCha8Rng, real: &[u8]) -> Vec<u8> {
    let mut v = real.to_vec();
    for _ in 0..rng.random_range(1..=8) {
        if v.is_empty() {
            v.push(rng.random());
            continue;
        }
        let i = rng.random_range(0..v.len());
        match rng.random_range(0..6) {
            0 => v[i] = rng.random(),
            1 => v[i] ^= 1 << rng.random_range(0..8),
            2 => v.insert(i, rng.random()),
            3 => {
                let j = (i + rng.random_range(1..64)).min(v.len());
                v.drain(i..j);
            }
            4 => {
                let j = (i + rng.random_range(1..64)).min(v.len());
                let piece = v[i..j].to_vec();
                let k = rng.random_range(0..v.len());
                v.splice(k..k, piece);
            }
            _ => v[i] = b"0,.\n -e9n"[rng.random_range(0..9)],
        }
    }
    v
}

fn fuzz(name: &str, seed: u64, header: &str, real: &[&[u8]], reader: &Reader<'_>) {
    let mut rng = common::rng(seed);
    let mut oks = 0;
    for k in 0..RANDOM_CASES {
        let input = if k % 2 == 0 {
            random_bytes(&mut rng)
        } else {
            random_text(&mut rng, header)
        };
        oks += usize::from(run(name, &format!("random case {k}"), reader, &input));
    }
    for k in 0..MUTATED_CASES {
        let input = mutate(&mut rng, real[k % real.len()]);
        oks += usize::from(run(name, &format!("mutated case {k}"), reader, &input));
    }
    for (r, file) in real.iter().enumerate() {
        assert!(reader(file), "{name}: real input {r} does not read");
        for k in 0..CUTS {
            // Evenly spread offsets, and every offset in the last 64 bytes.
            let at = if k < CUTS - 64 {
                k * file.len() / (CUTS - 64)
            } else {
                file.len() - (CUTS - k)
            };
            oks += usize::from(run(
                name,
                &format!("input {r} cut at {at}"),
                reader,
                &file[..at],
            ));
        }
    }
    eprintln!("{name}: {oks} of the inputs read without error");
}

fn opts(rng_strict: bool) -> ReadOptions {
    ReadOptions {
        strict: rng_strict,
        ..ReadOptions::default()
    }
}

#[test]
fn pose_csv_never_panics() {
    let real = common::bytes(common::POSE_CSV);
    let small: Vec<u8> = real
        .split(|&b| b == b'\n')
        .take(40)
        .collect::<Vec<_>>()
        .join(&b'\n');
    fuzz(
        "pose csv",
        1,
        "t,x,y,z,qx,qy,qz,qw,button\n",
        &[&real, &small],
        &|b| read_pose_csv(b, &opts(b.len() % 2 == 0)).is_ok(),
    );
}

#[test]
fn usf_never_panics() {
    let real = common::bytes(common::USF);
    fuzz("usf", 2, "", &[&real], &|b| {
        read_usf(b, &opts(false)).is_ok()
    });
}

#[test]
fn joint_csv_never_panics() {
    let chain = common::geomagic_chain();
    let real = common::bytes(common::JOINT_CSV);
    let small: Vec<u8> = real
        .split(|&b| b == b'\n')
        .take(40)
        .collect::<Vec<_>>()
        .join(&b'\n');
    fuzz(
        "joint csv",
        3,
        "t,waist,shoulder,elbow,yaw,pitch,roll\n",
        &[&real, &small],
        &|b| read_joint_csv(b, &chain, &opts(false)).is_ok(),
    );
}

/// A small file without CRCs (unchunked, or chunks without CRCs), so that mutations reach the
/// message decoders rather than stopping at a checksum.
fn small_mcaps(chain: &Chain) -> Vec<Vec<u8>> {
    let stream = read_pose_csv(&common::bytes(common::POSE_CSV)[..], &opts(false)).unwrap();
    let names = ["waist", "shoulder", "elbow", "yaw", "pitch", "roll"];
    let poses: Vec<Vec<u8>> = stream.samples[..60]
        .iter()
        .map(|s| {
            let q = s.pose.quaternion().coords;
            let p = s.pose.translation;
            pose_stamped(
                (s.t_s * 1e9) as i64,
                "base",
                [p.x, p.y, p.z],
                [q.x, q.y, q.z, q.w],
            )
        })
        .collect();
    let joints: Vec<Vec<u8>> = (0..60)
        .map(|k| joint_state(k * 10_000_000, &names, &[0.01 * k as f64; 6][..chain.dof()]))
        .collect();
    [Layout::Unchunked, Layout::Plain]
        .iter()
        .map(|&layout| {
            mcap(
                &[
                    Topic::new("/pose", POSE_STAMPED_TYPE, poses.clone()),
                    Topic::new("/joints", JOINT_STATE_TYPE, joints.clone()),
                ],
                layout,
            )
        })
        .collect()
}

#[test]
fn mcap_never_panics() {
    let chain = common::geomagic_chain();
    let real = common::bytes(common::MCAP);
    let small = small_mcaps(&chain);
    let reader = |b: &[u8]| {
        let pose = read_mcap(b, None, None, &opts(false)).is_ok();
        let joints = read_mcap(b, Some("/joints"), Some(&chain), &opts(false)).is_ok();
        let _ = read_mcap(b, Some("/phantom/joint_states"), Some(&chain), &opts(true));
        pose || joints
    };
    fuzz(
        "mcap",
        4,
        "\u{89}MCAP0\r\n",
        &[&real, &small[0], &small[1]],
        &reader,
    );
}

#[test]
fn mcap_record_running_past_its_chunk_does_not_panic() {
    // An uncompressed chunk whose first record claims more bytes than the chunk holds.
    let chain = common::geomagic_chain();
    let file = &small_mcaps(&chain)[1];
    let mut chunk = 8; // after the magic
    while file[chunk] != 0x06 {
        chunk += 9 + u64::from_le_bytes(file[chunk + 1..chunk + 9].try_into().unwrap()) as usize;
    }
    assert_eq!(
        file[chunk + 9 + 28..chunk + 9 + 32],
        [0, 0, 0, 0],
        "an uncompressed chunk"
    );
    // Chunk body: start, end, uncompressed size, crc, compression "", compressed size, records.
    let records = chunk + 9 + 8 + 8 + 8 + 4 + 4 + 8;
    for extra in [1u64, 100, 10_000, u32::MAX as u64] {
        let mut bad = file.clone();
        let len = u64::from_le_bytes(bad[records + 1..records + 9].try_into().unwrap());
        bad[records + 1..records + 9].copy_from_slice(&(len + extra).to_le_bytes());
        let _ = run(
            "mcap",
            "a record past its chunk",
            &|b| read_mcap(b, None, None, &opts(false)).is_ok(),
            &bad,
        );
    }
}
