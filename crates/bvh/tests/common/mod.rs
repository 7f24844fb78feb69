//! Helpers shared by the parser's integration tests. Where the files are and what the
//! manifests say is `kinema_testkit`'s job; this adds what needs the parser.
#![allow(dead_code)]

/// `parse` and the streaming reader at several odd chunk sizes give the same result (the
/// same error, too).
pub fn assert_streaming_agrees(name: &str, bytes: &[u8]) {
    let whole = kinema_bvh::parse(bytes);
    for (first, motion) in [(1, 1), (7, 13), (64, 4096), (1000, 100_000)] {
        let streamed = kinema_bvh::read_in_chunks(bytes, Some(bytes.len() as u64), first, motion);
        match (&whole, streamed) {
            (Ok(a), Ok(b)) => assert!(*a == b, "{name} in chunks of {first}/{motion} differs"),
            (Err(a), Err(kinema_bvh::LoadError::Parse(b))) => {
                assert_eq!(*a, b, "{name} in chunks of {first}/{motion}")
            }
            (a, b) => panic!("{name} in chunks of {first}/{motion}: {a:?} but {b:?}"),
        }
    }
}
