//! BVH, the input every user hands Kinema: parsed in memory and streamed in odd chunk sizes
//! (the two must agree, error for error), and what parses must pass the model's own checks
//! and survive writing and parsing again bit for bit. The property tests of kinema-bvh and
//! the `bvh_round_trip` fuzz target both hold parses to this.

use kinema_bvh::{Bvh, Motion, Skeleton, parse};

/// Parses every way the crate offers and checks they agree; a parse that succeeds must
/// survive a round trip.
pub fn check_parse(bytes: &[u8]) {
    let whole = parse(bytes);
    let streamed = kinema_bvh::read_in_chunks(bytes, None, 5, 17);
    match (&whole, &streamed) {
        (Ok(a), Ok(b)) => assert!(a == b, "in-memory and streaming parses differ"),
        (Err(a), Err(kinema_bvh::LoadError::Parse(b))) => assert_eq!(a, b),
        (a, b) => panic!("in-memory {a:?} but streaming {b:?}"),
    }
    if let Ok(bvh) = whole {
        assert_invariants(&bvh);
        assert_round_trip(&bvh);
    }
}

/// What the parser returns passes the public constructors' checks: the invariants that
/// `Skeleton`, `Motion` and `Bvh` state hold for parsed data too.
pub fn assert_invariants(bvh: &Bvh) {
    let parsed = bvh.skeleton();
    let skeleton = Skeleton::new(parsed.joints().to_vec(), parsed.end_sites().to_vec())
        .unwrap_or_else(|e| panic!("a parsed skeleton breaks an invariant: {e}"));
    let parsed = bvh.motion();
    let motion = Motion::new(
        parsed.frame_time(),
        parsed.frame_count(),
        parsed.channel_count(),
        parsed.values().to_vec(),
    )
    .unwrap_or_else(|e| panic!("a parsed motion breaks an invariant: {e}"));
    let rebuilt = Bvh::new(skeleton, motion)
        .unwrap_or_else(|e| panic!("parsed skeleton and motion disagree: {e}"));
    assert!(rebuilt.skeleton() == bvh.skeleton() && rebuilt.motion() == bvh.motion());
}

/// `parse(write(bvh))` equals `bvh`, skeleton and motion bit for bit (Debug prints every
/// f32 so that distinct values, `-0` included, print differently). Parsed motion is NaN-free:
/// non-finite input values are held from the previous frame.
pub fn assert_round_trip(bvh: &Bvh) {
    assert!(
        bvh.motion().values().iter().all(|v| v.is_finite()),
        "parsed motion holds a non-finite value"
    );
    let text = kinema_bvh::to_string(bvh)
        .unwrap_or_else(|e| panic!("the writer refuses parsed data: {e}"));
    let back = parse(text.as_bytes()).unwrap_or_else(|e| panic!("written text fails: {e}\n{text}"));
    let (written, original) = (
        format!("{:#?}", back.skeleton()),
        format!("{:#?}", bvh.skeleton()),
    );
    if written != original {
        let first = written
            .lines()
            .zip(original.lines())
            .position(|(w, o)| w != o)
            .unwrap_or(0);
        let context = |debug: &str| {
            debug
                .lines()
                .skip(first.saturating_sub(40))
                .take(42)
                .collect::<Vec<_>>()
                .join("\n")
        };
        panic!(
            "skeleton differs after round trip, near:\nread back:\n{}\noriginal:\n{}\nwritten text:\n{text}",
            context(&written),
            context(&original)
        );
    }
    assert_eq!(back.motion().frame_count(), bvh.motion().frame_count());
    assert_eq!(back.motion().channel_count(), bvh.motion().channel_count());
    assert_eq!(
        back.motion().frame_time().to_bits(),
        bvh.motion().frame_time().to_bits()
    );
    let bits = |m: &Motion| m.values().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(back.motion()), bits(bvh.motion()));
}
