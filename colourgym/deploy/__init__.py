"""Deploy stage: out to the boat.

Pre-training in simulation (:func:`pretrain`), the model file (:func:`save_model`,
:func:`load_model`: arrays and JSON, never pickle), naming at frame rate (:class:`ColourNamer`
and its RGB lookup table), the sun's position from a clock, a place and a heading for a model
that sees it (:func:`camera_sun`, :func:`solar_position`), datasets in and out, the ROS 1
node (``colourgym ros``, in the private ``_ros`` package) and names as VRX's scoring takes
them (:func:`scan_the_code`, :func:`dock_placard`). Optional parts (ONNX, COCO, ROS bags,
rospy) are imported only when used.
"""

from colourgym.deploy._data import Samples, export_dataset, read_samples
from colourgym.deploy._export import EXPORT_FORMATS, export_lut, export_onnx, onnx_learners
from colourgym.deploy._lut import LUT_SIZES, FilledTable, LookupTable, SunLookupTable, load_table
from colourgym.deploy._model import (
    FORMAT_VERSION,
    ColourModel,
    describe_model,
    load_model,
    probe_grid,
    read_header,
    save_model,
)
from colourgym.deploy._namer import ColourNamer, Naming, Region, TrainReport, region_mean
from colourgym.deploy._pretrain import check_cells, pretrain, simulate
from colourgym.deploy._sun import camera_sun, relative_azimuth, solar_position
from colourgym.deploy._vrx import (
    OFF_NAMES,
    VRX_COLOURS,
    VRX_SHAPES,
    ColourSequence,
    dock_placard,
    parse_dock_placard,
    scan_the_code,
    vrx_colour,
)

__all__ = [
    "LUT_SIZES",
    "FilledTable",
    "LookupTable",
    "SunLookupTable",
    "load_table",
    "ColourNamer",
    "Naming",
    "Region",
    "TrainReport",
    "region_mean",
    "FORMAT_VERSION",
    "ColourModel",
    "check_cells",
    "describe_model",
    "load_model",
    "Samples",
    "export_dataset",
    "read_samples",
    "EXPORT_FORMATS",
    "export_lut",
    "export_onnx",
    "onnx_learners",
    "simulate",
    "pretrain",
    "camera_sun",
    "relative_azimuth",
    "solar_position",
    "probe_grid",
    "read_header",
    "save_model",
    "OFF_NAMES",
    "VRX_COLOURS",
    "VRX_SHAPES",
    "ColourSequence",
    "dock_placard",
    "parse_dock_placard",
    "scan_the_code",
    "vrx_colour",
]
