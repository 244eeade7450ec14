//! Any byte stream into both decoders: no panic, and every delimited frame is either a message
//! or counted as dropped; a message decoded re-encodes to the very bytes it came from.
#![no_main]

use labyrint_proto::{encode, Decoder, ToPc, ToRobot, Wire, MAX_FRAME};
use libfuzzer_sys::fuzz_target;

fn check<M: Wire + PartialEq + core::fmt::Debug>(data: &[u8]) {
    let mut d = Decoder::<M>::new();
    let (mut frames, mut len, mut start) = (0u32, 0usize, 0usize);
    for (i, &b) in data.iter().enumerate() {
        if let Some(p) = d.push(b) {
            let mut out = [0u8; MAX_FRAME];
            let n = encode(&p.msg, p.seq, &mut out);
            assert_eq!(&out[..n], &data[start..=i], "a message that was not its own frame");
        }
        if b == 0 {
            frames += (len > 0) as u32;
            len = 0;
            start = i + 1;
        } else {
            len += 1;
        }
    }
    let s = d.stats();
    assert_eq!(s.ok + s.dropped(), frames);
}

fuzz_target!(|data: &[u8]| {
    check::<ToPc>(data);
    check::<ToRobot>(data);
});
