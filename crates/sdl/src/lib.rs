//! Hill's Scene Description Language: text → `tiler_scene::Scene`.
