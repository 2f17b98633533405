"""Run plans: which nodes exist, which process and host each lives in, who reads and writes each topic. No ROS."""

from .build import Attack, build_plan, check_plan, parse_discovery, parse_host
from .model import Link, NodeSpec, PlanError, ProcessSpec, RunPlan, TopicSpec, load_plan, plan_from_dict
from .options import PlanOptions

__all__ = ["Attack", "Link", "NodeSpec", "PlanError", "PlanOptions", "ProcessSpec", "RunPlan", "TopicSpec",
           "build_plan", "check_plan", "load_plan", "parse_discovery", "parse_host", "plan_from_dict"]
