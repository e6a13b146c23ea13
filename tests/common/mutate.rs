//! Text mutations shared by the fuzz-style suites (URDF and motion files): each takes the bytes
//! of a valid file and the random source, and returns the mutated bytes.

use super::Rng;

/// Replaces one number (a token of digits, '.', '-', 'e', '+' that starts a word) by one of
/// `hostile`; `None` when the text has no number.
pub fn replace_number(b: &[u8], hostile: &[&str], r: &mut Rng) -> Option<Vec<u8>> {
    let starts: Vec<usize> = (0..b.len())
        .filter(|&i| {
            (b[i].is_ascii_digit() || b[i] == b'-')
                && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'.'))
        })
        .collect();
    if starts.is_empty() {
        return None;
    }
    let i = starts[r.below(starts.len())];
    let mut j = i + 1;
    while j < b.len() && (b[j].is_ascii_digit() || b"-.eE+".contains(&b[j])) {
        j += 1;
    }
    let mut out = b[..i].to_vec();
    out.extend_from_slice(hostile[r.below(hostile.len())].as_bytes());
    out.extend_from_slice(&b[j..]);
    Some(out)
}

/// Deletes a range of 1 to `max_len` bytes.
pub fn delete_range(b: &[u8], max_len: usize, r: &mut Rng) -> Vec<u8> {
    let i = r.below(b.len().max(1)).min(b.len());
    let len = 1 + r.below(max_len);
    let mut out = b[..i].to_vec();
    out.extend_from_slice(&b[(i + len).min(b.len())..]);
    out
}

/// Repeats a range of 1 to `max_len` bytes in place (repeated rows, elements, names).
pub fn duplicate_range(b: &[u8], max_len: usize, r: &mut Rng) -> Vec<u8> {
    let i = r.below(b.len().max(1)).min(b.len());
    let len = 1 + r.below(max_len);
    let end = (i + len).min(b.len());
    let mut out = b[..end].to_vec();
    out.extend_from_slice(&b[i..end]);
    out.extend_from_slice(&b[end..]);
    out
}

/// Inserts one of `snippets` at a random place.
pub fn insert_snippet(b: &[u8], snippets: &[&str], r: &mut Rng) -> Vec<u8> {
    let i = r.below(b.len().max(1)).min(b.len());
    let mut out = b[..i].to_vec();
    out.extend_from_slice(snippets[r.below(snippets.len())].as_bytes());
    out.extend_from_slice(&b[i..]);
    out
}

/// Overwrites one byte with one of `bytes`.
pub fn overwrite_byte(b: &[u8], bytes: &[u8], r: &mut Rng) -> Vec<u8> {
    let i = r.below(b.len().max(1)).min(b.len().saturating_sub(1));
    let mut out = b.to_vec();
    if let Some(x) = out.get_mut(i) {
        *x = bytes[r.below(bytes.len())];
    }
    out
}
