"""Processing algorithms of the ``sarstereo`` provider, one class per module."""

from .attach_rpc import AttachRpcAlgorithm
from .block_adjustment import BlockAdjustmentAlgorithm
from .check_installation import CheckInstallationAlgorithm
from .dem_outlier_filter import DemOutlierFilterAlgorithm
from .despeckle import DespeckleAlgorithm
from .epipolar_curves import EpipolarCurvesAlgorithm
from .fit_rpc_gcp import FitRpcGcpAlgorithm
from .point_cloud_accuracy import PointCloudAccuracyAlgorithm
from .sar_rpc import SarRpcAlgorithm
from .sgm_point_cloud import SgmPointCloudAlgorithm
from .simulate_scene import SimulateSceneAlgorithm
from .tie_points import TiePointsAlgorithm


def algorithm_classes():
    """Every algorithm class the provider offers, in toolbox order."""
    return [SarRpcAlgorithm, FitRpcGcpAlgorithm, AttachRpcAlgorithm, TiePointsAlgorithm,
            BlockAdjustmentAlgorithm, SimulateSceneAlgorithm,
            EpipolarCurvesAlgorithm, DespeckleAlgorithm, SgmPointCloudAlgorithm, PointCloudAccuracyAlgorithm,
            DemOutlierFilterAlgorithm, CheckInstallationAlgorithm]
