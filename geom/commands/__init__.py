"""The commands of the ``geom`` command line, one module each (Fiona ``fio`` style).

:mod:`geom.cli` builds the group from :data:`COMMANDS`; what the commands
share (options, reading and writing GeoJSON streams, errors and exit codes)
is in :mod:`geom.commands.common`, how a place in a file is worded in
:mod:`geom.commands.locations`, the formats in :mod:`geom.formats`, and the work
on layers in :mod:`geom.layer`.

=================================  =====================================
module                             commands
=================================  =====================================
:mod:`~geom.commands.boolean`      union, intersection, difference, xor, union_all
:mod:`~geom.commands.dissolve`     dissolve
:mod:`~geom.commands.overlay`      overlay
:mod:`~geom.commands.validate`     validate
:mod:`~geom.commands.info`         info
:mod:`~geom.commands.render`       render
:mod:`~geom.commands.scene`        scene merge, section, boolean, render
=================================  =====================================
"""

from __future__ import annotations

import click

from geom.commands.boolean import COMMANDS as BOOLEAN_COMMANDS
from geom.commands.dissolve import dissolve
from geom.commands.info import info
from geom.commands.overlay import overlay
from geom.commands.render import render
from geom.commands.scene import scene
from geom.commands.validate import validate

__all__ = ["COMMANDS"]

COMMANDS: list[click.Command] = [
    *BOOLEAN_COMMANDS,
    dissolve,
    overlay,
    validate,
    info,
    render,
    scene,
]
