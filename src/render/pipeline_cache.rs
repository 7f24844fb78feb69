//! A wgpu pipeline cache kept on disk between launches, so that a GPU driver that compiles
//! pipelines at creation finds the last launch's work instead of compiling again.
//!
//! It exists where the backend has one (`wgpu::Features::PIPELINE_CACHE`: Vulkan) and a cache
//! folder is known: `$XDG_CACHE_HOME/kinema`, else `$HOME/.cache/kinema`. The file is named
//! after the adapter (`wgpu::util::pipeline_cache_key`); wgpu and the driver check that its
//! data came from the same driver version and start empty where it did not. What reaches the
//! driver must be what it once wrote (creating a cache from other bytes is undefined
//! behaviour), so the file carries its length and a hash of its data, and one that does not
//! match them (cut short, written over) is passed over and replaced.

use std::hash::{Hash, Hasher};
use std::io;
use std::path::{Path, PathBuf};

use super::Gpu;

/// The file's first bytes: which program and layout wrote it.
const MAGIC: &[u8; 8] = b"KINPC001";

pub struct DiskPipelineCache {
    pub cache: wgpu::PipelineCache,
    path: PathBuf,
}

impl DiskPipelineCache {
    /// The cache in `dir` for `gpu`'s adapter, empty where no file is there yet or its file
    /// does not check out; `None` where the device has no pipeline caches.
    pub fn open(gpu: &Gpu, dir: &Path) -> Option<DiskPipelineCache> {
        if !gpu
            .device
            .features()
            .contains(wgpu::Features::PIPELINE_CACHE)
        {
            return None;
        }
        let path = dir.join(wgpu::util::pipeline_cache_key(&gpu.adapter.get_info())?);
        let data = std::fs::read(&path)
            .ok()
            .and_then(|file| checked_data(&file));
        // SAFETY: `data` is what `get_data` of a cache for an adapter of this key returned,
        // written by `save` and checked against its length and hash; wgpu checks its
        // header against this adapter and driver (`fallback`: an empty cache where it does
        // not match).
        let cache = unsafe {
            gpu.device
                .create_pipeline_cache(&wgpu::PipelineCacheDescriptor {
                    label: Some("kinema pipelines"),
                    data: data.as_deref(),
                    fallback: true,
                })
        };
        Some(DiskPipelineCache { cache, path })
    }

    /// Writes what the driver holds now, whole or not at all (a temporary file renamed).
    pub fn save(&self) -> io::Result<()> {
        match self.cache.get_data() {
            Some(data) => write(&self.path, &data),
            None => Ok(()),
        }
    }

    /// `save` on a thread of its own (the file is synced to disk before it is renamed),
    /// logging a failure: a cache not written costs the next launch its compile, no more.
    pub fn save_in_background(self) {
        std::thread::spawn(move || {
            if let Err(error) = self.save() {
                log::warn!(
                    "cannot keep the pipeline cache in {}: {error}",
                    self.path.display()
                );
            }
        });
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

fn write(path: &Path, data: &[u8]) -> io::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    kinema_core::files::write_whole(path, &file_bytes(data))
}

/// The file for `data`: `MAGIC`, the data's length and hash (little-endian u64s), the data.
fn file_bytes(data: &[u8]) -> Vec<u8> {
    let mut file = Vec::with_capacity(data.len() + 24);
    file.extend_from_slice(MAGIC);
    file.extend_from_slice(&(data.len() as u64).to_le_bytes());
    file.extend_from_slice(&hash_of(data).to_le_bytes());
    file.extend_from_slice(data);
    file
}

/// `$XDG_CACHE_HOME/kinema`, else `$HOME/.cache/kinema`; `None` without either.
pub fn default_dir() -> Option<PathBuf> {
    let non_empty = |name| std::env::var_os(name).filter(|value| !value.is_empty());
    non_empty("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|| non_empty("HOME").map(|home| Path::new(&home).join(".cache")))
        .map(|dir| dir.join("kinema"))
}

/// The driver's data in a file `save` wrote, if it is whole and unchanged.
fn checked_data(file: &[u8]) -> Option<Vec<u8>> {
    let rest = file.strip_prefix(MAGIC)?;
    let (length, rest) = rest.split_first_chunk::<8>()?;
    let (hash, data) = rest.split_first_chunk::<8>()?;
    let whole = u64::from_le_bytes(*length) == data.len() as u64;
    (whole && u64::from_le_bytes(*hash) == hash_of(data)).then(|| data.to_vec())
}

fn hash_of(data: &[u8]) -> u64 {
    // SipHash with fixed keys: the same bytes hash the same in every run of this build (a
    // build whose std hashes otherwise only loses the cache once).
    let mut hasher = std::hash::DefaultHasher::new();
    data.hash(&mut hasher);
    hasher.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_whole_file_gives_its_data_and_a_damaged_one_nothing() {
        let data = b"driver bytes \x00\x01\x02".to_vec();
        let file = file_bytes(&data);
        assert_eq!(checked_data(&file), Some(data.clone()));
        assert_eq!(checked_data(&file[..file.len() - 1]), None, "cut short");
        let mut changed = file.clone();
        *changed.last_mut().unwrap() ^= 1;
        assert_eq!(checked_data(&changed), None, "a byte changed");
        let mut longer = file.clone();
        longer.push(0);
        assert_eq!(checked_data(&longer), None, "a byte more");
        assert_eq!(checked_data(b"KINPC001"), None);
        assert_eq!(checked_data(b""), None);
        assert_eq!(checked_data(&file_bytes(b"")), Some(Vec::new()));
    }
}
