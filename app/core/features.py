"""The smallest set of capabilities a scene uses.

`Features` is hashable: the gpu renderer compiles one program per value (a `#define` block
app/gpu/programs.py makes from its fields), the cpu renderer skips the terms it leaves out,
the viewer shows only the panels and formula terms it names. Colours and intensities are
not features, so dragging a slider never changes it; only a term switching on (attenuation
leaving (1,0,0), emission leaving black, a light changing type) selects another, cached,
program.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields

from .model import Scene

# The coefficients of d = 1 / (s_c + s_l r + s_q r^2), in Light.attenuation's order.
ATTENUATION_TERMS = ("constant", "linear", "quadratic")


@dataclass(frozen=True)
class Features:
    shading: str = "gouraud"  # flat | gouraud | phong
    specular: str = "blinn"  # blinn | phong
    interpolation: str = "perspective"  # perspective | screen
    lighting: bool = True
    n_directional: int = 0
    n_point: int = 0
    n_spot: int = 0
    attenuation: bool = False
    # Which coefficients of d some positional light has off GL's default (s_c = 1, s_l = 0,
    # s_q = 0): "constant", "linear", "quadratic". The gpu program reads only those (on
    # llvmpipe each uniform a fragment reads costs a gather); the others are the default
    # for every light, so d is the same number.
    attenuation_terms: frozenset[str] = field(default=frozenset(), metadata={"detail": True})
    fog: str | None = None  # linear | exp | exp2 | None
    fog_radial: bool = False
    blending: bool = False
    two_side: bool = False
    local_viewer: bool = False
    color_material: bool = False
    emission: bool = False
    separate_specular: bool = False
    lecture_form: frozenset[str] = frozenset()

    @property
    def n_lights(self) -> int:
        return self.n_directional + self.n_point + self.n_spot

    @classmethod
    def from_scene(cls, scene: Scene) -> Features:
        lights = scene.enabled_lights if scene.lighting else ()
        objects = scene.objects
        return cls(
            shading=scene.shading.model,
            specular=scene.shading.specular,
            interpolation=scene.shading.interpolation,
            lighting=scene.lighting,
            n_directional=sum(light.type == "directional" for light in lights),
            n_point=sum(light.type == "point" for light in lights),
            n_spot=sum(light.type == "spot" for light in lights),
            attenuation=any(light.has_attenuation for light in lights),
            attenuation_terms=frozenset(
                term for light in lights if light.has_attenuation
                for term, value, default in zip(ATTENUATION_TERMS, light.attenuation,
                                                (1.0, 0.0, 0.0), strict=True)
                if value != default),
            fog=scene.fog.mode if scene.fog is not None else None,
            fog_radial=scene.fog is not None and scene.fog.distance == "radial",
            blending=any(o.blend is not None for o in objects),
            two_side=scene.lighting and scene.light_model.two_side,
            local_viewer=scene.lighting and scene.light_model.local_viewer,
            color_material=scene.lighting and any(o.color_material is not None for o in objects),
            emission=scene.lighting
            and any(o.material.has_emission or o.back.has_emission for o in objects),
            separate_specular=scene.lighting and scene.light_model.separate_specular,
            lecture_form=frozenset(scene.lecture_form),
        )

    @classmethod
    def everything(cls, shading: str = "gouraud") -> Features:
        """Every capability on, 8 lights of each kind: what an unspecialized program
        carries, for comparing with the specialized one."""
        return cls(
            shading=shading,
            n_directional=8,
            n_point=8,
            n_spot=8,
            attenuation=True,
            attenuation_terms=frozenset(ATTENUATION_TERMS),
            fog="exp2",
            blending=True,
            two_side=True,
            local_viewer=True,
            color_material=True,
            emission=True,
            separate_specular=True,
        )

    def describe(self) -> str:
        """One line for logs and the viewer: only what is on, and not the details of how
        the gpu program computes a capability already named (attenuation_terms)."""
        parts = []
        for f in fields(self):
            v = getattr(self, f.name)
            if v in (False, 0, None, frozenset()) or f.metadata.get("detail"):
                continue
            if isinstance(v, frozenset):
                v = ",".join(sorted(v))
            parts.append(f.name if v is True else f"{f.name}={v}")
        return " ".join(parts)
