"""16-byte loads and stores of the packed per-particle vec4 and the vec4i neighbour entries.

Warp's vec4 / vec4i are arrays of four 4-byte scalars with 4-byte alignment, so a load of one
compiles to four 32-bit loads. The arrays these helpers touch come from ``wp.zeros`` (aligned
to at least 16 bytes) with element strides that are multiples of 16 bytes, so on CUDA they are
read and written as one 128-bit access (``ld.global.v4``, ``st.global.v4``): the neighbour
loops are bound by these gathers. On CPU they are ordinary array accesses.
"""

import warp as wp

wp.set_module_options({"enable_backward": False})

__all__ = ["load_vec4", "load_entry", "store_entry"]

_LOAD_VEC4 = """
#if defined(__CUDA_ARCH__)
    const float4 v = *reinterpret_cast<const float4*>(reinterpret_cast<const char*>(a.data) + (size_t)i * a.strides[0]);
    return wp::vec4(v.x, v.y, v.z, v.w);
#else
    return wp::index(a, i);
#endif
"""

_LOAD_ENTRY = """
#if defined(__CUDA_ARCH__)
    const int4 v = *reinterpret_cast<const int4*>(
        reinterpret_cast<const char*>(a.data) + (size_t)k * a.strides[0] + (size_t)i * a.strides[1]);
    return wp::vec4i(v.x, v.y, v.z, v.w);
#else
    return wp::index(a, k, i);
#endif
"""

_STORE_ENTRY = """
#if defined(__CUDA_ARCH__)
    *reinterpret_cast<int4*>(reinterpret_cast<char*>(a.data) + (size_t)k * a.strides[0] + (size_t)i * a.strides[1]) =
        make_int4(v[0], v[1], v[2], v[3]);
#else
    wp::index(a, k, i) = v;
#endif
"""


@wp.func_native(_LOAD_VEC4)
def load_vec4(a: wp.array(dtype=wp.vec4), i: int) -> wp.vec4:
    """a[i] in one 16-byte load."""
    ...


@wp.func_native(_LOAD_ENTRY)
def load_entry(a: wp.array2d(dtype=wp.vec4i), k: int, i: int) -> wp.vec4i:
    """a[k, i] in one 16-byte load."""
    ...


@wp.func_native(_STORE_ENTRY)
def store_entry(a: wp.array2d(dtype=wp.vec4i), k: int, i: int, v: wp.vec4i):
    """a[k, i] = v in one 16-byte store."""
    ...
