"""The View3D sidebar panel "tritex" and the progress bar in the status bar."""

import bpy

from . import props, runner

#: The running job's (fraction, text) for the status bar, or None.
_PROGRESS = {"now": None}


def show_progress(context, fraction, text: str = "") -> None:
    """Show ``fraction`` (0-1) and ``text`` in the status bar; ``None`` hides the bar."""
    _PROGRESS["now"] = None if fraction is None else (fraction, text)
    workspace = getattr(context, "workspace", None)
    if workspace is not None:
        # Setting the status text also redraws the status bar, where draw_status puts the bar.
        workspace.status_text_set(None if fraction is None else f"{text}   (Esc to cancel)")


def draw_status(self, context):
    now = _PROGRESS["now"]
    if now is not None:
        self.layout.progress(factor=now[0], type="BAR", text=f"tritex {now[0]:.0%}")


class VIEW3D_PT_tritex(bpy.types.Panel):
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "tritex"
    bl_label = "tritex"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.tritex
        try:
            props.executable(context)
        except runner.RunError as exc:
            box = layout.box()
            box.label(text="tritex not found", icon="ERROR")
            box.label(text=str(exc))
            return
        col = layout.column(align=True)
        for name in props.OPTION_NAMES:
            col.prop(settings, name)
        now = _PROGRESS["now"]
        if now is not None:
            layout.progress(factor=now[0], type="BAR", text=now[1])
            return
        modes = [("CUT", "Textured copy", "MOD_UVPROJECT")]
        if props.can_bake(context):
            modes.append(("BAKE", "Bake onto UVs", "TEXTURE"))
        for mode, text, icon in modes:
            op = layout.operator("tritex.texture", text=text, icon=icon)
            op.mode = mode
            for name in props.OPTION_NAMES:
                setattr(op, name, getattr(settings, name))
        if len(modes) == 1:
            layout.label(text="Bake: needs a tritex with 'tritex bake'", icon="INFO")


CLASSES = (VIEW3D_PT_tritex,)


def register():
    bpy.types.STATUSBAR_HT_header.append(draw_status)


def unregister():
    bpy.types.STATUSBAR_HT_header.remove(draw_status)
