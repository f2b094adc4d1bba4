"""The demo scenes as data: which objects lie where, in which colour, and what is pointed at.

`scripts/make_demo_scenes.py` turns this catalogue into the committed JSON + PNG files; the
stories and the chat load those files. Boxes are in pixels of a 640x480 picture. Each scene
is built to make one kind of ambiguity easy to tell a story about.
"""
from __future__ import annotations

from dataclasses import dataclass

from dialog_agent.scenes.draw import SceneObject

IMAGE_SIZE = (640, 480)


@dataclass(frozen=True)
class DemoScene:
    name: str
    objects: tuple[SceneObject, ...]
    pointed: tuple[int, ...]  # the default gesture; stories override it


def scene_object(id_: int, label: str, colour: str, bbox: tuple[int, int, int, int]) -> SceneObject:
    """One block of the catalogue: an object id, its label, its one colour and its box."""
    return SceneObject(id=id_, label=label, bbox=bbox, colour=colour)


DEMO_SCENES: dict[str, DemoScene] = {
    scene.name: scene
    for scene in (
        # Everything at once: two cups in different colours, two bowls, fruit, cutlery.
        DemoScene("kitchen_table", (
            scene_object(1, "apple", "red", (60, 300, 130, 370)),
            scene_object(2, "banana", "yellow", (150, 320, 290, 370)),
            scene_object(3, "cup", "red", (310, 270, 390, 370)),
            scene_object(4, "cup", "green", (410, 270, 490, 370)),
            scene_object(5, "bowl", "white", (40, 170, 200, 250)),
            scene_object(6, "bowl", "blue", (230, 160, 420, 250)),
            scene_object(7, "knife", "grey", (450, 190, 610, 220)),
            scene_object(8, "bottle", "green", (530, 240, 590, 400)),
        ), pointed=(3, 4)),
        # The minimal colour ambiguity: "that cup" -> "the red or the green one?"
        DemoScene("two_cups", (
            scene_object(1, "cup", "red", (170, 220, 290, 370)),
            scene_object(2, "cup", "green", (350, 220, 470, 370)),
        ), pointed=(1, 2)),
        # Label ambiguity between different fruit: "that fruit" / "the orange".
        DemoScene("fruit_bowl", (
            scene_object(1, "apple", "red", (120, 300, 200, 380)),
            scene_object(2, "orange", "orange", (230, 305, 305, 380)),
            scene_object(3, "banana", "yellow", (330, 330, 500, 385)),
            scene_object(4, "bowl", "white", (200, 150, 440, 260)),
        ), pointed=(1, 2)),
        # Same label, told apart by position and size: left small, middle big, right medium.
        DemoScene("three_bowls", (
            scene_object(1, "bowl", "white", (60, 300, 170, 350)),
            scene_object(2, "bowl", "blue", (230, 230, 430, 350)),
            scene_object(3, "bowl", "white", (480, 275, 620, 350)),
        ), pointed=(1, 2, 3)),
        # An office desk: COCO labels outside the kitchen.
        DemoScene("office_desk", (
            scene_object(1, "laptop", "grey", (50, 150, 290, 330)),
            scene_object(2, "cell phone", "black", (330, 300, 380, 390)),
            scene_object(3, "book", "blue", (420, 170, 570, 270)),
            scene_object(4, "scissors", "red", (420, 320, 540, 380)),
            scene_object(5, "mouse", "white", (320, 200, 370, 260)),
        ), pointed=(2, 5)),
        # Three grey pieces of cutlery: only the label or the position tells them apart.
        DemoScene("cutlery", (
            scene_object(1, "fork", "grey", (70, 300, 230, 332)),
            scene_object(2, "knife", "grey", (260, 300, 420, 330)),
            scene_object(3, "spoon", "grey", (450, 296, 610, 336)),
            scene_object(4, "bottle", "blue", (280, 110, 345, 270)),
        ), pointed=(1, 2, 3)),
    )
}
