//! Fixed-length number lists of input files, read with their length checked. serde's `[f64; N]`
//! reads the first N entries of a longer list and (with the toml crate) drops the rest without a
//! word, so `joint_ranges = [[0, 1, 3]]` or `gravity = [0, 0, -9.81, 4]` would be taken as valid.
//! Use `#[serde(deserialize_with = "tendon_core::exact_len::array")]` (or `arrays` for a list
//! of them).

use serde::de::Error;
use serde::{Deserialize, Deserializer};

/// `[f64; N]` from a list of exactly N numbers.
pub fn array<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    let v = Vec::<f64>::deserialize(d)?;
    <[f64; N]>::try_from(v.as_slice())
        .map_err(|_| D::Error::custom(format!("{} numbers, expected {N}", v.len())))
}

/// `Vec<[f64; N]>` from a list of lists of exactly N numbers each.
pub fn arrays<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<Vec<[f64; N]>, D::Error> {
    let v = Vec::<Vec<f64>>::deserialize(d)?;
    v.iter()
        .enumerate()
        .map(|(i, x)| {
            <[f64; N]>::try_from(x.as_slice()).map_err(|_| {
                D::Error::custom(format!(
                    "entry {}: {} numbers, expected {N}",
                    i + 1,
                    x.len()
                ))
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use serde::Deserialize;

    #[derive(Deserialize, Debug)]
    struct S {
        #[serde(deserialize_with = "super::array")]
        g: [f64; 3],
        #[serde(deserialize_with = "super::arrays")]
        r: Vec<[f64; 2]>,
    }

    #[test]
    fn lengths_are_checked() {
        let ok: S = serde_json::from_str(r#"{"g": [0, 0, -9.81], "r": [[0, 1], [2, 3]]}"#).unwrap();
        assert_eq!(ok.g, [0.0, 0.0, -9.81]);
        assert_eq!(ok.r, vec![[0.0, 1.0], [2.0, 3.0]]);
        let e = serde_json::from_str::<S>(r#"{"g": [0, 0, -9.81, 4], "r": []}"#).unwrap_err();
        assert!(e.to_string().contains("4 numbers, expected 3"), "{e}");
        let e =
            serde_json::from_str::<S>(r#"{"g": [0, 0, 1], "r": [[0, 1], [0, 1, 3]]}"#).unwrap_err();
        assert!(
            e.to_string().contains("entry 2: 3 numbers, expected 2"),
            "{e}"
        );
        assert!(serde_json::from_str::<S>(r#"{"g": [0, 1], "r": []}"#).is_err());
    }
}
