"""The planners of the course: each builds the graph of a scene and hands it to a shared search.

``result``       :class:`PathResult`: what every planner returns (reasons as data)
``dual_grid``    :func:`plan`: the paper's two matrices, one per elbow (Steps 1-7)
``joint_space``  :func:`plan_joint_space`: one grid over the joints (θ1, θ2, d)
``metric``       :func:`plan_metric`: Dijkstra and A* on the dual grid, moves costing metres
``sampling``     :func:`plan_sampling`: RRT-Connect and PRM over the joints, every edge certified
"""
from .result import PathResult, Unreached
from .dual_grid import DualGrid, PlanResult, backtrack, crossover_mask, dual_fill, dual_grid, plan
from .joint_space import JointPlanResult, plan_joint_space
from .metric import MetricPlanResult, plan_metric
from .sampling import SamplingPlanResult, plan_sampling

__all__ = ["PathResult", "Unreached", "DualGrid", "PlanResult", "backtrack", "crossover_mask", "dual_fill",
           "dual_grid", "plan", "JointPlanResult", "plan_joint_space",
           "MetricPlanResult", "plan_metric", "SamplingPlanResult", "plan_sampling"]
