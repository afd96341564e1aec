"""``bpy.ops.tritex.texture``: texture the selected mesh objects with the tritex executable.

From a script or in background mode (:meth:`execute`) each object is done in turn, waiting for
tritex; from the UI (:meth:`invoke`) a modal operator follows the process on a timer, shows a
progress bar in the status bar and stops it on Esc. Either way a failure is reported as
tritex's one sentence and adds nothing to the scene.
"""

import os
import shutil
import tempfile

import bpy

from . import props, runner, scene, ui


class Job:
    """One object: exported and handed to a tritex process at once, brought back by
    :meth:`finish`."""

    def __init__(self, context, obj, mode: str, options: dict, executable: str, folder: str):
        self.name, self.mode = obj.name, mode
        if mode == "BAKE" and not obj.data.uv_layers:
            raise runner.RunError("the mesh has no UV map to bake into; unwrap it first "
                                  "(UV > Unwrap) or make a textured copy instead")
        stem = os.path.join(folder, f"{len(os.listdir(folder))}")
        source = f"{stem}-in.glb"
        self.output = f"{stem}-out.glb" if mode == "CUT" else f"{stem}-baked.png"
        scene.export_object(context, obj, source, uvs=mode == "BAKE")
        self.source = source
        command = "texture" if mode == "CUT" else "bake"
        self.run = runner.Run(runner.command_line(
            executable, mode, source, self.output, options,
            runner.command_flags(executable, command)))

    def finish(self, context) -> str:
        """Bring the result into the scene; what was done, in words."""
        self.run.check()
        source = bpy.data.objects.get(self.name)
        if source is None:
            raise runner.RunError(f"'{self.name}' was deleted while tritex ran")
        with scene.Added() as added:
            try:
                if self.mode == "CUT":
                    copies = scene.place_copy(scene.import_result(context, self.output), source)
                    return f"{self.name}: added {', '.join(o.name for o in copies)}"
                image = scene.load_image(self.output, f"{self.name}.tritex")
                scene.attach_image(source, image)
                return f"{self.name}: baked a {image.size[0]}x{image.size[1]} image"
            except Exception:
                added.done()
                added.remove()
                raise


def _sentence(exc: Exception) -> str:
    """An exception as one line for Blender's report (never a traceback)."""
    text = str(exc).strip().splitlines()
    text = text[-1] if text else type(exc).__name__
    return text if isinstance(exc, (runner.RunError, RuntimeError)) else \
        f"{type(exc).__name__}: {text}"


@props._options
class TRITEX_OT_texture(bpy.types.Operator):
    """Texture the selected mesh objects with tritex"""

    bl_idname = "tritex.texture"
    bl_label = "Texture with tritex"
    # No REGISTER: a redo from the Adjust panel would run tritex again with the UI blocked.
    bl_options = {"UNDO"}

    __annotations__ = {"mode": bpy.props.EnumProperty(
        name="Mode", items=props.mode_items,
        description="CUT: a textured copy; BAKE: the texture on the object's own UVs")}

    @classmethod
    def poll(cls, context):
        return context.mode == "OBJECT" and any(o.type == "MESH"
                                                for o in context.selected_objects)

    # -- shared ------------------------------------------------------------------------------

    def _prepare(self, context) -> bool:
        try:
            self._exe = props.executable(context)
        except runner.RunError as exc:
            self.report({"ERROR"}, str(exc))
            return False
        if self.mode == "BAKE" and not runner.offers(self._exe, "bake"):
            self.report({"ERROR"}, f"{self._exe} has no 'bake' command; update tritex")
            return False
        self._options = {n: getattr(self, n) for n in props.OPTION_NAMES}
        self._names = [o.name for o in context.selected_objects if o.type == "MESH"]
        self._total = len(self._names)
        self._folder = tempfile.mkdtemp(prefix="tritex-blender-")
        self._done, self._failed, self._job = 0, 0, None
        return True

    def _start_next(self, context) -> bool:
        """Start the next object's run; False when none is left."""
        while self._names:
            name = self._names.pop(0)
            obj = bpy.data.objects.get(name)
            if obj is None:
                continue
            try:
                self._job = Job(context, obj, self.mode, self._options, self._exe,
                                self._folder)
                return True
            except Exception as exc:
                self._fail(name, exc)
        self._job = None
        return False

    def _finish_job(self, context) -> None:
        job, self._job = self._job, None
        try:
            self.report({"INFO"}, job.finish(context))
            for note in job.run.progress.notes:
                note = note.removeprefix(f"{job.source}: ")  # the temporary file's name
                self.report({"INFO"}, f"tritex: {job.name}: {note}")
            self._done += 1
        except Exception as exc:
            self._fail(job.name, exc)

    def _fail(self, name: str, exc: Exception) -> None:
        self._failed += 1
        self.report({"ERROR"}, f"{name}: {_sentence(exc)}")

    def _end(self) -> set:
        shutil.rmtree(self._folder, ignore_errors=True)
        return {"FINISHED"} if self._done else {"CANCELLED"}

    # -- synchronous: scripts, tests, background mode -----------------------------------------

    def execute(self, context):
        if not self._prepare(context):
            return {"CANCELLED"}
        while self._start_next(context):
            self._job.run.wait()
            self._finish_job(context)
        return self._end()

    # -- modal: the UI ------------------------------------------------------------------------

    def invoke(self, context, event):
        if bpy.app.background or context.window is None:
            return self.execute(context)
        if not self._prepare(context):
            return {"CANCELLED"}
        if not self._start_next(context):
            return self._end()
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        self._show(context)
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        if event.type == "ESC" and event.value == "PRESS":
            self._job.run.kill()
            self._job = None
            self.report({"WARNING"}, "tritex: cancelled; the running object was left as it was")
            return self._stop(context, cancelled=True)
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        if self._job.run.poll():
            self._finish_job(context)
            if not self._start_next(context):
                return self._stop(context)
        self._show(context)
        return {"RUNNING_MODAL"}

    def _show(self, context) -> None:
        job = self._job
        index = self._done + self._failed
        fraction = (index + job.run.progress.fraction) / self._total
        text = f"tritex: {job.name} ({index + 1}/{self._total}): {job.run.progress.label}"
        ui.show_progress(context, fraction, text)

    def _stop(self, context, cancelled: bool = False) -> set:
        context.window_manager.event_timer_remove(self._timer)
        ui.show_progress(context, None)
        result = self._end()
        return {"CANCELLED"} if cancelled and not self._done else result


CLASSES = (TRITEX_OT_texture,)
