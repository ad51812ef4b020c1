"""The renderer's own process: draws synergrasp scenes with the ``mujoco`` Python package.

Started by :mod:`synergrasp._render` as ``python _render_worker.py`` (by path, so that the
``synergrasp`` package and whatever the caller imported, torch among them, stay out of this
process) with ``MUJOCO_GL`` set to the backend to try. An OpenGL backend that fails can abort a
process (libc++abi on a second context attempt) and Mesa's LLVM clashes with torch's (mujoco#644);
here either ends this process only, and the caller reports it as a ``RenderError``.

Protocol, on stdin and stdout: each message is a 4-byte little-endian length and a pickle.
Requests are tuples; every request gets one reply, ``("ok", value)`` or ``("error", message)``:

- ``("init", width, height)``: makes an OpenGL context of that size; replies the backend's name.
- ``("frame", key, xml_or_None, qpos, mocap_pos, mocap_quat, camera, size_scale)``: the scene
  ``key`` (compiled from ``xml`` the first time the key is seen) in that state, the geoms of the
  body ``object`` scaled by ``size_scale`` about its origin; replies the RGB frame's bytes,
  ``height * width * 3`` uint8.
- ``("close",)``: frees the contexts and exits; end of input does the same.
"""

import os
import sys

if __name__ == "__main__":
    # by path, Python puts this file's folder (the synergrasp package) first on sys.path; its
    # module names must not shadow the standard library's or numpy's
    _here = os.path.dirname(os.path.abspath(__file__))
    sys.path[:] = [p for p in sys.path if os.path.abspath(p or ".") != _here]

import pickle  # noqa: E402
import struct  # noqa: E402

# A scene with a floor, a light and a camera: the init request draws one frame of it, so that a
# backend that cannot render fails there, before any real scene is sent.
_PROBE_XML = """<mujoco><worldbody><light pos="0 0 1"/><geom type="plane" size="1 1 0.1"/>
<camera name="c" pos="0 -1 1" xyaxes="1 0 0 0 0.7 0.7"/></worldbody></mujoco>"""


# Mesa's software rasterisers draw MuJoCo's default 4096-pixel shadow map at 7 frames/s (480 x
# 480, 2 cores); at 2048 pixels, 15 frames/s, the picture the same but for the shadows' edges.
SOFTWARE_SHADOW_SIZE = 2048
_SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast")


def _read(src):
    head = src.read(4)
    if len(head) < 4:
        return None
    (n,) = struct.unpack("<I", head)
    return pickle.loads(src.read(n))


def _write(dst, msg):
    b = pickle.dumps(msg, protocol=pickle.HIGHEST_PROTOCOL)
    dst.write(struct.pack("<I", len(b)) + b)
    dst.flush()


class _Worker:
    def __init__(self):
        import mujoco  # reads MUJOCO_GL, set by the caller

        self.mj = mujoco
        self.width = self.height = 0
        self.scenes = {}
        self.key = None
        self.renderer = None
        self.software = False

    def init(self, width, height):
        self.width, self.height = int(width), int(height)
        model = self.mj.MjModel.from_xml_string(_PROBE_XML)
        self._use(None, model)
        data = self.mj.MjData(model)
        self.mj.mj_forward(model, data)
        self.renderer.update_scene(data, camera="c")
        self.renderer.render()
        from OpenGL import GL  # the context is current: which rasteriser draws

        name = (GL.glGetString(GL.GL_RENDERER) or b"").decode(errors="replace")
        self.software = any(s in name.lower() for s in _SOFTWARE_RENDERERS)
        return os.environ.get("MUJOCO_GL", "")

    def _use(self, key, model):
        if self.renderer is not None:
            self.renderer.close()
        if self.software:
            model.vis.quality.shadowsize = min(model.vis.quality.shadowsize, SOFTWARE_SHADOW_SIZE)
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, self.width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, self.height)
        self.renderer = self.mj.Renderer(model, height=self.height, width=self.width)
        self.key = key

    def frame(self, key, xml, qpos, mocap_pos, mocap_quat, camera, size_scale):
        mj = self.mj
        if key not in self.scenes:
            if xml is None:
                raise RuntimeError(f"scene {key!r} was never sent")
            model = mj.MjModel.from_xml_string(xml)
            body = mj.mj_name2id(model, mj.mjtObj.mjOBJ_BODY, "object")
            geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] == body]
            nominal = (model.geom_size[geoms].copy(), model.geom_pos[geoms].copy(), model.geom_rbound[geoms].copy())
            self.scenes[key] = (model, mj.MjData(model), geoms, nominal)
        model, data, geoms, (size, pos, rbound) = self.scenes[key]
        if model.nq != len(qpos) or model.nmocap != len(mocap_pos):
            raise RuntimeError(f"the scene's MJCF has nq={model.nq}, nmocap={model.nmocap}; the environment's world has nq={len(qpos)}, nmocap={len(mocap_pos)}")
        if self.key != key:
            self._use(key, model)
        model.geom_size[geoms] = size * size_scale
        model.geom_pos[geoms] = pos * size_scale
        model.geom_rbound[geoms] = rbound * size_scale
        data.qpos[:] = qpos
        data.mocap_pos[:] = mocap_pos
        data.mocap_quat[:] = mocap_quat
        mj.mj_forward(model, data)
        if camera is None:
            camera = "front" if mj.mj_name2id(model, mj.mjtObj.mjOBJ_CAMERA, "front") >= 0 else -1
        self.renderer.update_scene(data, camera=camera)
        return self.renderer.render().tobytes()

    def close(self):
        if self.renderer is not None:
            self.renderer.close()
            self.renderer = None


def main():
    # The protocol's channel is a duplicate of stdout; stdout itself goes to stderr, so that
    # nothing MuJoCo or OpenGL prints can corrupt a message.
    out = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    src = os.fdopen(os.dup(0), "rb")
    worker = None
    while True:
        req = _read(src)
        if req is None or req[0] == "close":
            break
        try:
            if worker is None:
                worker = _Worker()
            if req[0] == "init":
                reply = worker.init(*req[1:])
            elif req[0] == "frame":
                reply = worker.frame(*req[1:])
            else:
                raise ValueError(f"unknown request {req[0]!r}")
            _write(out, ("ok", reply))
        except Exception as e:  # reported to the caller, which raises RenderError with it
            _write(out, ("error", f"{type(e).__name__}: {e}"))
    if worker is not None:
        worker.close()


if __name__ == "__main__":
    main()
