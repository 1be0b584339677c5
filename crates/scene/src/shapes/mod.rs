//! The generic shapes of SDL, tessellated triangle by triangle exactly as
//! `shared/shapes.md` says (vertex order included: flat shading takes each
//! triangle's last vertex).
