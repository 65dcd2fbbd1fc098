//! The cost of signing and verifying one command (HMAC-SHA256, `batwing_protocol::auth`):
//! `encode_signed` of a motor command, and the rig's side, `decode_command` plus
//! `Frame::verify`, against plain `encode`/`decode` of the same message.

use batwing_protocol::auth::{Key, Signer, Verifier, SECRET_LEN};
use batwing_protocol::{
    decode, decode_command, encode, encode_signed, MotorCommand, MAX_MESSAGE_LEN,
};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

const EXPR: &str = "batwing/rig/rig1/cmd/motor";

fn bench(c: &mut Criterion) {
    let key = Key::new([7; SECRET_LEN]);
    let mut signer = Signer::new(key.clone(), 0, 0);
    let cmd = MotorCommand {
        seq: 1000,
        owner: signer.id(),
        frequency_hz: 9.09,
        ramp_hz_per_s: 40.0,
        stop: false,
    };
    let mut buf = [0u8; MAX_MESSAGE_LEN];
    c.bench_function("encode (unsigned)", |b| {
        b.iter(|| encode(black_box(&cmd), &mut buf).unwrap().len())
    });
    let mut stamp = 1u64;
    c.bench_function("encode_signed", |b| {
        b.iter(|| {
            stamp += 1;
            encode_signed(black_box(&cmd), &mut signer, EXPR, stamp, &mut buf)
                .unwrap()
                .len()
        })
    });
    let mut plain = [0u8; MAX_MESSAGE_LEN];
    let n = encode(&cmd, &mut plain).unwrap().len();
    c.bench_function("decode (unsigned)", |b| {
        b.iter(|| decode::<MotorCommand>(black_box(&plain[..n])).unwrap())
    });
    // Fresh frames for the verifier: each is taken once.
    let frames: Vec<Vec<u8>> = (0..100_000u64)
        .map(|i| {
            encode_signed(&cmd, &mut signer, EXPR, 1_000_000 + i, &mut buf)
                .unwrap()
                .to_vec()
        })
        .collect();
    let mut verifier = Verifier::default();
    verifier.keys.add(key).unwrap();
    let mut i = 0;
    c.bench_function("decode_command + verify", |b| {
        b.iter(|| {
            let f = &frames[i % frames.len()];
            i += 1;
            let frame = decode_command::<MotorCommand>(black_box(f)).unwrap();
            // A frame seen before is a replay: the cost is the same either way.
            let _ = black_box(frame.verify(&mut verifier, EXPR));
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
