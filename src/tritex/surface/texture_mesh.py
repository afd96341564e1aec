"""The texture mesh (placeholder while the remesher is written)."""
from dataclasses import dataclass
@dataclass
class TextureMesh:
    pass
def texture_mesh(*a, **k):
    raise NotImplementedError
