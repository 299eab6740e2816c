//! `fmuResourceLocation`: an RFC 3986 `file` URI naming the unpacked `resources/` folder.

use std::fmt;
use std::path::PathBuf;
use url::Url;

/// Why a resource location cannot be used.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ResourceError {
    Missing,
    NotAUri { location: String, reason: String },
    NotFile { location: String, scheme: String },
    RemoteHost { location: String, host: String },
    NotAPath { location: String },
}

impl fmt::Display for ResourceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ResourceError::Missing => write!(f, "fmuResourceLocation is NULL or empty; the FMU needs its resources/ folder (rulebase.json)"),
            ResourceError::NotAUri { location, reason } => write!(f, "fmuResourceLocation {location:?} is not a URI ({reason}); expected file:///absolute/path/resources"),
            ResourceError::NotFile { location, scheme } => write!(f, "fmuResourceLocation {location:?} has scheme {scheme:?}; only file URIs are supported"),
            ResourceError::RemoteHost { location, host } => write!(f, "fmuResourceLocation {location:?} names host {host:?}; only local files (no host or localhost) are supported"),
            ResourceError::NotAPath { location } => write!(f, "fmuResourceLocation {location:?} does not name an absolute local path"),
        }
    }
}

impl std::error::Error for ResourceError {}

/// Turns `file:///abs`, `file:/abs` or `file://localhost/abs` (percent-encoded) into a path.
pub fn resource_dir(location: &str) -> Result<PathBuf, ResourceError> {
    if location.is_empty() {
        return Err(ResourceError::Missing);
    }
    let url = Url::parse(location).map_err(|e| ResourceError::NotAUri {
        location: location.to_string(),
        reason: e.to_string(),
    })?;
    if url.scheme() != "file" {
        return Err(ResourceError::NotFile {
            location: location.to_string(),
            scheme: url.scheme().to_string(),
        });
    }
    match url.host_str() {
        None | Some("") | Some("localhost") => {}
        Some(host) => {
            return Err(ResourceError::RemoteHost {
                location: location.to_string(),
                host: host.to_string(),
            })
        }
    }
    url.to_file_path().map_err(|()| ResourceError::NotAPath {
        location: location.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_three_forms_and_percent_encoding() {
        for loc in [
            "file:///tmp/a%20b/resources",
            "file:/tmp/a%20b/resources",
            "file://localhost/tmp/a%20b/resources",
        ] {
            assert_eq!(
                resource_dir(loc).unwrap(),
                PathBuf::from("/tmp/a b/resources"),
                "{loc}"
            );
        }
        assert_eq!(
            resource_dir("file:///tmp/%C3%A9t%C3%A9/r%25").unwrap(),
            PathBuf::from("/tmp/été/r%")
        );
    }

    #[test]
    fn refusals() {
        assert_eq!(resource_dir(""), Err(ResourceError::Missing));
        assert!(matches!(
            resource_dir("/tmp/x"),
            Err(ResourceError::NotAUri { .. })
        ));
        assert!(matches!(
            resource_dir("http://x/y"),
            Err(ResourceError::NotFile { .. })
        ));
        assert!(matches!(
            resource_dir("file://server/share"),
            Err(ResourceError::RemoteHost { .. })
        ));
    }
}
