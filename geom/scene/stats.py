"""What a scene operation computed and what it skipped."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["SceneStats"]


@dataclass(slots=True)
class SceneStats:
    """Counts of one scene operation (:attr:`geom.scene.Scene.stats` holds the last).

    Attributes
    ----------
    operation : str
        ``"read"``, ``"boolean"``, ``"merge"``, ``"section"``, ``"pick"``,
        ``"project"`` or ``"render"``.
    faces : int
        Faces the operation was given (both operands for ``boolean``).
    planes : int
        Planes of the scene (both operands' planes together for ``boolean``).
    planes_computed : int
        Planes on which the kernel ran.
    planes_skipped : int
        ``boolean``: planes only one operand has (their faces passed through or
        were dropped without computing).
    pairs_tested : int
        ``boolean``: face pairs (one of each operand, on a common plane) whose boxes
        meet; ``render``: face pairs whose screen boxes meet.
    pairs_skipped : int
        Face pairs of the same kind whose boxes are disjoint.
    faces_tested : int
        ``section``, ``pick``: faces tested in full.
    faces_skipped_by_sphere : int
        Faces whose bounding sphere the ray or cutting plane misses.
    faces_skipped_by_box : int
        Faces whose sphere is met but whose bounding box is missed.
    kernel_calls : int
        Boolean operations run by geom's kernel.

    Examples
    --------
    >>> SceneStats("pick", faces=10, faces_skipped_by_sphere=9, faces_tested=1).skipped
    9
    """

    operation: str
    faces: int = 0
    planes: int = 0
    planes_computed: int = 0
    planes_skipped: int = 0
    pairs_tested: int = 0
    pairs_skipped: int = 0
    faces_tested: int = 0
    faces_skipped_by_sphere: int = 0
    faces_skipped_by_box: int = 0
    kernel_calls: int = 0

    @property
    def skipped(self) -> int:
        """Everything skipped: planes, face pairs and faces.

        Examples
        --------
        >>> SceneStats("boolean", planes_skipped=2, pairs_skipped=5).skipped
        7
        """
        return (
            self.planes_skipped
            + self.pairs_skipped
            + self.faces_skipped_by_sphere
            + self.faces_skipped_by_box
        )
