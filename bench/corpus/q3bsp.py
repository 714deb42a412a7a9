"""Quake 3 BSP (version 46) to triangles: the world model's solid faces.

Reads the lumps a renderer needs for geometry: textures (for the solid/sky flags), vertexes,
meshverts, faces and models. Faces of type 1 (polygon) and 3 (mesh) are triangle lists over
meshverts; type 2 (Bezier patch) is tessellated, each 3x3 control block into a grid of
`PATCH_STEPS` x `PATCH_STEPS` quads; billboards (type 4) have no surface. Only model 0 (the
static world) is read: other models are doors and platforms that move. Coordinates are
Quake units (+Z up); the corpus scales them by 0.0254 m per unit.
"""
import struct

LUMP_TEXTURES, LUMP_MODELS, LUMP_VERTEXES, LUMP_MESHVERTS, LUMP_FACES = 1, 7, 10, 11, 13
CONTENTS_SOLID = 0x1
CONTENTS_PLAYERCLIP = 0x10000
PATCH_STEPS = 4


class BspError(ValueError):
    pass


def _lump(data, directory, index, record_size):
    offset, length = directory[index]
    if offset < 0 or length < 0 or offset + length > len(data) or length % record_size:
        raise BspError("lump %d: offset %d length %d outside the file or not a multiple of %d"
                       % (index, offset, length, record_size))
    return offset, length // record_size


def _bezier3(c0, c1, c2, t):
    a, b, c = (1 - t) * (1 - t), 2 * t * (1 - t), t * t
    return tuple(a * c0[k] + b * c1[k] + c * c2[k] for k in range(3))


def _tessellate_patch(points, width, height):
    """Triangles of a Q3 patch: a grid of 3x3 biquadratic blocks sharing their borders."""
    if width < 3 or height < 3 or width % 2 == 0 or height % 2 == 0:
        return [], []
    vertices, triangles = [], []
    n = PATCH_STEPS
    for by in range(0, height - 1, 2):
        for bx in range(0, width - 1, 2):
            block = [[points[(by + j) * width + bx + i] for i in range(3)] for j in range(3)]
            base = len(vertices)
            for sv in range(n + 1):
                column = [_bezier3(block[0][i], block[1][i], block[2][i], sv / n) for i in range(3)]
                for su in range(n + 1):
                    vertices.append(_bezier3(column[0], column[1], column[2], su / n))
            for sv in range(n):
                for su in range(n):
                    a = base + sv * (n + 1) + su
                    triangles.append((a, a + 1, a + n + 2))
                    triangles.append((a, a + n + 2, a + n + 1))
    return vertices, triangles


def read_bsp(data):
    """Returns (vertices, triangles) of the world's solid surfaces, in Quake units."""
    if len(data) < 8 + 17 * 8 or data[:4] != b"IBSP":
        raise BspError("not a Quake 3 BSP (no IBSP header)")
    version = struct.unpack_from("<i", data, 4)[0]
    if version != 46:
        raise BspError("BSP version %d, expected 46" % version)
    directory = [struct.unpack_from("<ii", data, 8 + 8 * i) for i in range(17)]

    off, count = _lump(data, directory, LUMP_TEXTURES, 72)
    solid_texture = []
    for i in range(count):
        _flags, contents = struct.unpack_from("<ii", data, off + 72 * i + 64)
        solid_texture.append(bool(contents & (CONTENTS_SOLID | CONTENTS_PLAYERCLIP)))

    off, count = _lump(data, directory, LUMP_VERTEXES, 44)
    positions = [struct.unpack_from("<3f", data, off + 44 * i) for i in range(count)]
    off, count = _lump(data, directory, LUMP_MESHVERTS, 4)
    meshverts = struct.unpack_from("<%di" % count, data, off)
    off, model_count = _lump(data, directory, LUMP_MODELS, 40)
    if model_count == 0:
        raise BspError("no models")
    first_face, face_count = struct.unpack_from("<ii", data, off + 24)
    faces_off, total_faces = _lump(data, directory, LUMP_FACES, 104)
    if first_face < 0 or first_face + face_count > total_faces:
        raise BspError("model 0 faces outside the faces lump")

    vertices, triangles = [], []
    index_of = {}

    def vertex(p):
        key = (round(p[0], 4), round(p[1], 4), round(p[2], 4))
        if key not in index_of:
            index_of[key] = len(vertices)
            vertices.append(key)
        return index_of[key]

    for f in range(first_face, first_face + face_count):
        texture, _effect, kind, first_vertex, vertex_count, first_meshvert, meshvert_count = \
            struct.unpack_from("<7i", data, faces_off + 104 * f)
        width, height = struct.unpack_from("<2i", data, faces_off + 104 * f + 96)
        if not (0 <= texture < len(solid_texture)) or not solid_texture[texture]:
            continue
        if first_vertex < 0 or first_vertex + vertex_count > len(positions):
            raise BspError("face %d: vertices outside the vertex lump" % f)
        if kind in (1, 3):
            if first_meshvert < 0 or first_meshvert + meshvert_count > len(meshverts):
                raise BspError("face %d: meshverts outside the lump" % f)
            for t in range(0, meshvert_count - 2, 3):
                corner = [first_vertex + meshverts[first_meshvert + t + k] for k in range(3)]
                if any(not (0 <= c < len(positions)) for c in corner):
                    raise BspError("face %d: meshvert outside the vertex lump" % f)
                tri = tuple(vertex(positions[c]) for c in corner)
                if len(set(tri)) == 3:
                    triangles.append(tri)
        elif kind == 2:
            if width * height != vertex_count:
                continue
            grid = positions[first_vertex:first_vertex + vertex_count]
            patch_vertices, patch_triangles = _tessellate_patch(grid, width, height)
            ids = [vertex(p) for p in patch_vertices]
            for a, b, c in patch_triangles:
                tri = (ids[a], ids[b], ids[c])
                if len(set(tri)) == 3:
                    triangles.append(tri)
    if not triangles:
        raise BspError("no solid faces in the world model")
    return vertices, triangles
