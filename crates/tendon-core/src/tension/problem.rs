//! Problem files (placeholder, filled below).
