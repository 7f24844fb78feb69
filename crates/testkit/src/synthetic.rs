//! Large inputs made from real ones, for benchmarks and memory checks.

/// Repeats the motion rows of a real BVH file until the text reaches `target_bytes`, and
/// rewrites `Frames:` to match, so the result is a valid file of real frames.
pub fn repeat_motion_rows(bvh_text: &[u8], target_bytes: usize) -> Vec<u8> {
    repeat_rows_until(bvh_text, |bytes, _| bytes >= target_bytes)
}

/// The same, repeated until the motion has exactly `frames` frames (at least one).
pub fn repeat_motion_to_frames(bvh_text: &[u8], frames: usize) -> Vec<u8> {
    repeat_rows_until(bvh_text, |_, count| count >= frames)
}

/// Repeats the rows until `done(text bytes, frames)`.
fn repeat_rows_until(bvh_text: &[u8], done: impl Fn(usize, usize) -> bool) -> Vec<u8> {
    let text = String::from_utf8_lossy(bvh_text);
    let motion = text
        .find("MOTION")
        .expect("a BVH file with a MOTION section");
    let frames_line = motion + text[motion..].find('\n').expect("MOTION line") + 1;
    let time_line = frames_line + text[frames_line..].find('\n').expect("Frames: line") + 1;
    let rows_start = time_line + text[time_line..].find('\n').expect("Frame Time: line") + 1;
    let rows: Vec<&str> = text[rows_start..]
        .lines()
        .filter(|l| !l.trim().is_empty())
        .collect();
    assert!(!rows.is_empty(), "no motion rows to repeat");
    let hierarchy = &text[..frames_line];
    let frame_time_line = &text[time_line..rows_start];
    let mut body = String::new();
    let mut frames = 0usize;
    'fill: loop {
        for row in &rows {
            body.push_str(row.trim_end());
            body.push('\n');
            frames += 1;
            if done(hierarchy.len() + body.len(), frames) {
                break 'fill;
            }
        }
    }
    format!("{hierarchy}Frames: {frames}\n{frame_time_line}{body}").into_bytes()
}
