#version 460
// Miss of the photon-sphere traces (miss index kPhotonMissIndex): nothing to do, the any-hit
// shaders did the work. Host binds nothing it reads.
#extension GL_EXT_ray_tracing : require

void main() {}
