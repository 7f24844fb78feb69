//! Where the whitespace is, 64 bytes at a time: the motion scan finds every token's start
//! from these masks, so that reading one number never waits on the length of the one before
//! (a chain of dependent loads that had set the scan's pace).
//!
//! The rule itself is `number::is_space`; on x86_64 the mask is computed with SSE2, which
//! every x86_64 CPU has, 16 bytes to an instruction, and elsewhere byte by byte with that
//! rule. A test checks the two agree on every byte value in every position.

/// Bytes a mask covers.
pub(crate) const BLOCK: usize = 64;

/// Bit k set where byte `from + k` is whitespace (`is_space`); past the end of `bytes`, every
/// bit is set, as if the text went on in whitespace.
#[inline]
pub(crate) fn whitespace_mask(bytes: &[u8], from: usize) -> u64 {
    match bytes.get(from..from + BLOCK) {
        Some(block) => block_mask(block.try_into().unwrap_or(&[b' '; BLOCK])),
        None => {
            let mut padded = [b' '; BLOCK];
            let rest = &bytes[from.min(bytes.len())..];
            padded[..rest.len()].copy_from_slice(rest);
            block_mask(&padded)
        }
    }
}

/// Bit k set where a token (a run of non-whitespace) starts in a block whose whitespace
/// mask is `whitespace`: a byte that is not whitespace after one that is. `whitespace_before`
/// is 1 where the byte before the block is whitespace (or the block starts a chunk). Every
/// scan and count finds tokens by this rule.
#[inline(always)]
pub(crate) fn token_starts(whitespace: u64, whitespace_before: u64) -> u64 {
    !whitespace & ((whitespace << 1) | whitespace_before)
}

/// How many tokens (runs of non-whitespace) start in `bytes[from.at..]` (`token_starts`).
pub(crate) fn token_count(bytes: &[u8], from: crate::scan_position::Resume) -> usize {
    let mut whitespace_before = from.whitespace_before;
    (from.at..bytes.len())
        .step_by(BLOCK)
        .map(|block| {
            let whitespace = whitespace_mask(bytes, block);
            let starts = token_starts(whitespace, whitespace_before);
            whitespace_before = whitespace >> (BLOCK - 1);
            starts.count_ones() as usize
        })
        .sum()
}

/// `is_space` of each of 16 bytes, as all-ones lanes: the rule in SSE2 (every x86_64 CPU
/// has it), for the whitespace masks and the vector number reader (`number_sse`).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn space_lanes(bytes: std::arch::x86_64::__m128i) -> std::arch::x86_64::__m128i {
    use std::arch::x86_64::{
        _mm_cmpeq_epi8, _mm_min_epu8, _mm_or_si128, _mm_set1_epi8, _mm_sub_epi8,
    };
    // SAFETY: SSE2 is part of the x86_64 baseline, so every x86_64 CPU runs these.
    unsafe {
        let blank = _mm_cmpeq_epi8(bytes, _mm_set1_epi8(b' ' as i8));
        // Tab, LF, vertical tab, form feed and CR are 9..=13: shifted down by 9 they are the
        // bytes whose unsigned minimum with 4 is themselves.
        let shifted = _mm_sub_epi8(bytes, _mm_set1_epi8(9));
        let control = _mm_cmpeq_epi8(_mm_min_epu8(shifted, _mm_set1_epi8(4)), shifted);
        _mm_or_si128(blank, control)
    }
}

/// `is_space` of each of 64 bytes as the bits of a mask: the rule in AVX-512BW, for the scan
/// that reads eight numbers at a time (`scan_avx512`).
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "avx512f,avx512bw")]
pub(crate) fn space_bits(bytes: std::arch::x86_64::__m512i) -> u64 {
    use std::arch::x86_64::{
        _mm512_cmpeq_epi8_mask, _mm512_cmple_epu8_mask, _mm512_set1_epi8, _mm512_sub_epi8,
    };
    let blank = _mm512_cmpeq_epi8_mask(bytes, _mm512_set1_epi8(b' ' as i8));
    // As in `space_lanes`: tab to CR are 9..=13.
    let shifted = _mm512_sub_epi8(bytes, _mm512_set1_epi8(9));
    blank | _mm512_cmple_epu8_mask(shifted, _mm512_set1_epi8(4))
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn block_mask(block: &[u8; BLOCK]) -> u64 {
    use std::arch::x86_64::{_mm_loadu_si128, _mm_movemask_epi8};
    let mut mask = 0u64;
    for (index, sixteen) in block.chunks_exact(16).enumerate() {
        // SAFETY: SSE2 is part of the x86_64 baseline, so every x86_64 CPU runs these; the
        // load reads the 16 bytes of `sixteen`, at any alignment.
        let bits = unsafe {
            let bytes = _mm_loadu_si128(sixteen.as_ptr().cast());
            _mm_movemask_epi8(space_lanes(bytes)) as u16
        };
        mask |= u64::from(bits) << (16 * index);
    }
    mask
}

#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn block_mask(block: &[u8; BLOCK]) -> u64 {
    block.iter().enumerate().fold(0, |mask, (index, &byte)| {
        mask | (u64::from(crate::number::is_space(byte)) << index)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::number::is_space;

    fn by_rule(bytes: &[u8], from: usize) -> u64 {
        (0..BLOCK).fold(0, |mask, k| {
            let space = bytes.get(from + k).is_none_or(|&byte| is_space(byte));
            mask | (u64::from(space) << k)
        })
    }

    #[test]
    fn agrees_with_the_rule_on_every_byte_in_every_position() {
        for byte in 0..=255u8 {
            for position in 0..BLOCK {
                let mut block = [b'7'; BLOCK];
                block[position] = byte;
                assert_eq!(
                    whitespace_mask(&block, 0),
                    by_rule(&block, 0),
                    "byte {byte:#04x} at {position}"
                );
            }
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx512_bits_agree_with_the_rule_on_every_byte() {
        if !(is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("avx512bw")) {
            return;
        }
        for byte in 0..=255u8 {
            let mut block = [b'7'; BLOCK];
            for position in [0, 17, 63] {
                block[position] = byte;
            }
            // SAFETY: the CPU has AVX-512F and BW, checked above; the load reads `block`.
            let bits =
                unsafe { space_bits(std::arch::x86_64::_mm512_loadu_si512(block.as_ptr().cast())) };
            assert_eq!(bits, by_rule(&block, 0), "byte {byte:#04x}");
        }
    }

    #[test]
    fn the_end_reads_as_whitespace() {
        let text = b"1.5\t-2\r\n3";
        for from in 0..=text.len() + 3 {
            assert_eq!(
                whitespace_mask(text, from),
                by_rule(text, from),
                "from {from}"
            );
        }
        assert_eq!(whitespace_mask(text, 0) & 0b1_1111_1111, 0b0_1100_1000);
    }
}
