//! Scene + camera → pixels: a software OpenGL 1.x fixed-function pipeline.
