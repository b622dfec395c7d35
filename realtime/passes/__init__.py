"""The passes of the real-time pipeline, in the order ``realtime.pipeline`` runs them."""

from realtime.passes.caustic_map import CausticMapPass
from realtime.passes.final import FinalPass
from realtime.passes.photon_caustics import PhotonCausticsPass
from realtime.passes.reflection import ReflectionPass
from realtime.passes.refraction import RefractionPass
from realtime.passes.shadow_map import ShadowMapPass
from realtime.passes.trapped_light import TrappedLightPass
from realtime.passes.water_depth import WaterDepthPass
from realtime.passes.water_surface import WaterSurfacePass

__all__ = ["CausticMapPass", "FinalPass", "PhotonCausticsPass", "ReflectionPass",
           "RefractionPass", "ShadowMapPass", "TrappedLightPass", "WaterDepthPass",
           "WaterSurfacePass"]
