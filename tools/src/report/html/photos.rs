//! The photos the HTML report shows, each a PNG in a `data:` URI, stored once: a survey photo
//! that several test points show (their nearest cell's, nearest in heading) is kept once.

use anyhow::{anyhow, Context, Result};
use std::collections::BTreeMap;
use wivi_localizer::dataset::Photos;

/// The page's photos, in the order first asked for.
#[derive(Debug, Default)]
pub struct PhotoStore {
    /// `data:image/png;base64,…` of each photo.
    pub uris: Vec<String>,
    /// Index in `uris` of survey photo (record id, photo index).
    survey: BTreeMap<(usize, usize), usize>,
}

impl PhotoStore {
    /// Adds photo `i` of `photos` (a test point's own); its index.
    pub fn add(&mut self, photos: &Photos, i: usize) -> Result<usize> {
        self.uris.push(data_uri(&png(photos, i)?));
        Ok(self.uris.len() - 1)
    }

    /// Photo `i` of survey record `record`'s `photos`, added the first time; its index.
    pub fn survey(&mut self, record: usize, photos: &Photos, i: usize) -> Result<usize> {
        if let Some(&k) = self.survey.get(&(record, i)) {
            return Ok(k);
        }
        let k = self.add(photos, i)?;
        self.survey.insert((record, i), k);
        Ok(k)
    }
}

/// Photo `i` of `photos` as PNG bytes.
fn png(photos: &Photos, i: usize) -> Result<Vec<u8>> {
    if i >= photos.count {
        return Err(anyhow!(
            "photo {i} asked of a record with {} photos",
            photos.count
        ));
    }
    let img = image::RgbImage::from_raw(photos.width, photos.height, photos.photo(i).to_vec())
        .ok_or_else(|| anyhow!("a photo's pixel buffer has the wrong size"))?;
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )
    .context("cannot encode a photo as PNG")?;
    Ok(bytes)
}

/// `bytes` of a PNG as a `data:` URI.
pub fn data_uri(bytes: &[u8]) -> String {
    format!("data:image/png;base64,{}", base64(bytes))
}

/// Standard base64 (RFC 4648, section 4) with padding.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for k in 0..4 {
            if k <= chunk.len() {
                s.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_the_rfc_4648_test_vectors() {
        // RFC 4648, section 10.
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(plain.as_bytes()), coded, "{plain}");
        }
        assert_eq!(base64(&[0xff, 0xfe, 0xfd]), "//79");
    }

    #[test]
    fn a_survey_photo_shown_twice_is_stored_once() {
        let photos = Photos {
            count: 2,
            width: 2,
            height: 1,
            pixels: vec![10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120],
        };
        let mut store = PhotoStore::default();
        let a = store.survey(7, &photos, 1).unwrap();
        let b = store.survey(7, &photos, 1).unwrap();
        let c = store.add(&photos, 1).unwrap();
        assert_eq!((a, b, c), (0, 0, 1));
        assert_eq!(store.uris[0], store.uris[1]);
        assert!(store.uris[0].starts_with("data:image/png;base64,iVBORw0KGgo"));
        // The PNG decodes back to the photo's pixels.
        let img = image::load_from_memory(&png(&photos, 1).unwrap()).unwrap();
        assert_eq!(img.to_rgb8().into_raw(), vec![70, 80, 90, 100, 110, 120]);
        assert!(store.add(&photos, 2).is_err());
    }
}
