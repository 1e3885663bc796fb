//! Fuzzing the reader: random bytes and mutations of a valid RIB end in frames or a located
//! error, never a panic (a bounded number of cases, so it is fast).

use proptest::prelude::*;
use rib::{FrameReader, RibReader};

const VALID: &str = r#"Format 32 24 1
FrameBegin 1
Projection "perspective" "fov" [45]
Translate 0 0 4
WorldBegin
LightSource "pointlight" 1 "from" [0 2 0] "intensity" 3
AttributeBegin
Attribute "identifier" "name" "a"
Surface "plastic" "Kd" 0.5
Sphere 1 -1 1 270
Torus 1 0.25 0 360 180
Patch "bicubic" "P" [0 0 0 1 0 0 2 0 0 3 0 0 0 1 0 1 1 0 2 1 0 3 1 0 0 2 0 1 2 0 2 2 0 3 2 0 0 3 0 1 3 0 2 3 0 3 3 0]
PointsPolygons [3 3] [0 1 2 0 2 3] "P" [0 0 0 1 0 0 1 1 0 0 1 0] "st" [0 0 1 0 1 1 0 1]
AttributeEnd
WorldEnd
FrameEnd
"#;

/// Reads every frame; an error must carry a location (or be an open failure).
fn read(text: &str) {
    let mut r = FrameReader::new(RibReader::from_text("f.rib", text));
    for _ in 0..1000 {
        match r.next_frame() {
            Ok(Some(_)) => {}
            Ok(None) => return,
            Err(e) => {
                assert!(e.location().is_some(), "{e}");
                let _ = e.report();
                return;
            }
        }
    }
    panic!("more than 1000 frames from a short text");
}

#[test]
fn the_valid_text_reads() {
    let mut r = FrameReader::new(RibReader::from_text("f.rib", VALID));
    let f = r.next_frame().unwrap().unwrap();
    assert_eq!(f.world.primitives.len(), 4);
    assert!(r.next_frame().unwrap().is_none());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        read(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn mutated_rib_never_panics(
        edits in proptest::collection::vec((0usize..VALID.len(), any::<u8>(), 0u8..3), 1..8)
    ) {
        let mut bytes = VALID.as_bytes().to_vec();
        for (at, b, op) in edits {
            let at = at.min(bytes.len());
            match op {
                0 if at < bytes.len() => bytes[at] = b,
                1 => bytes.insert(at, b),
                _ => { bytes.truncate(at.max(1)); }
            }
        }
        read(&String::from_utf8_lossy(&bytes));
    }
}
