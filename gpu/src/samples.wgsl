// prism's per-sample readback: a multisampled R32Uint target (coverage ids or triangle ids)
// copied sample by sample into a storage buffer, pixel after pixel top row first, each pixel's
// samples in order (copy_texture_to_buffer cannot read a multisampled texture).

@group(0) @binding(0) var ids: texture_multisampled_2d<u32>;
@group(0) @binding(1) var<storage, read_write> out: array<u32>;

@compute @workgroup_size(8, 8)
fn unpack(@builtin(global_invocation_id) g: vec3<u32>) {
    let size = textureDimensions(ids);
    if g.x >= size.x || g.y >= size.y {
        return;
    }
    let n = textureNumSamples(ids);
    let base = (g.y * size.x + g.x) * n;
    for (var s = 0u; s < n; s += 1u) {
        out[base + s] = textureLoad(ids, vec2<i32>(g.xy), i32(s)).x;
    }
}
