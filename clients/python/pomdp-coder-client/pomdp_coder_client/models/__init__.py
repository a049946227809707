""" Contains all the data models used in inputs/outputs """

from .add_episodes import AddEpisodes
from .area import Area
from .assemble_model_set import AssembleModelSet
from .assemble_model_set_programs import AssembleModelSetPrograms
from .belief_search_planner import BeliefSearchPlanner
from .belief_search_planner_kind import BeliefSearchPlannerKind
from .belief_search_settings import BeliefSearchSettings
from .belief_summary import BeliefSummary
from .category import Category
from .cell_state import CellState
from .cell_status import CellStatus
from .change import Change
from .change_action import ChangeAction
from .code import Code
from .counterexample import Counterexample
from .counterexample_condition import CounterexampleCondition
from .coverage_answer import CoverageAnswer
from .coverage_stat import CoverageStat
from .create_dataset import CreateDataset
from .create_session import CreateSession
from .dataset_list import DatasetList
from .dataset_view import DatasetView
from .deleted import Deleted
from .demo_spec import DemoSpec
from .dependents import Dependents
from .distribution_answer import DistributionAnswer
from .distribution_method import DistributionMethod
from .distribution_request import DistributionRequest
from .distribution_request_condition import DistributionRequestCondition
from .domain_list import DomainList
from .domain_methods import DomainMethods
from .domain_view import DomainView
from .domain_view_samples_per_condition_type_0 import DomainViewSamplesPerConditionType0
from .draw_method import DrawMethod
from .episode_evidence_answer import EpisodeEvidenceAnswer
from .episode_time import EpisodeTime
from .episode_view import EpisodeView
from .error_body import ErrorBody
from .evidence_answer import EvidenceAnswer
from .evidence_request import EvidenceRequest
from .evidence_request_episodes_item_item import EvidenceRequestEpisodesItemItem
from .evidence_request_kinds import EvidenceRequestKinds
from .exchange_list import ExchangeList
from .exchange_view import ExchangeView
from .experiment_list import ExperimentList
from .experiment_request import ExperimentRequest
from .experiment_status import ExperimentStatus
from .fallback import Fallback
from .filter_method import FilterMethod
from .filter_report import FilterReport
from .fit_report import FitReport
from .fit_request import FitRequest
from .fit_settings import FitSettings
from .kind_summary import KindSummary
from .learning_time import LearningTime
from .likelihood_change import LikelihoodChange
from .lookahead_planner import LookaheadPlanner
from .lookahead_planner_kind import LookaheadPlannerKind
from .lookahead_settings import LookaheadSettings
from .mark import Mark
from .message import Message
from .method import Method
from .model_kind import ModelKind
from .model_outcome import ModelOutcome
from .model_set_list import ModelSetList
from .model_set_program import ModelSetProgram
from .model_set_view import ModelSetView
from .model_set_view_programs import ModelSetViewPrograms
from .node_list import NodeList
from .node_stat import NodeStat
from .node_view import NodeView
from .normalizer import Normalizer
from .observed_step import ObservedStep
from .outcome import Outcome
from .outcome_share import OutcomeShare
from .picture import Picture
from .place import Place
from .plan_answer import PlanAnswer
from .planner_kind import PlannerKind
from .planner_preset import PlannerPreset
from .planner_settings import PlannerSettings
from .planning_report import PlanningReport
from .policy import Policy
from .pomcp_planner import PomcpPlanner
from .pomcp_planner_kind import PomcpPlannerKind
from .pomcp_settings import PomcpSettings
from .program_list import ProgramList
from .program_view import ProgramView
from .proposer_choice_type_0 import ProposerChoiceType0
from .proposer_choice_type_1 import ProposerChoiceType1
from .proposer_choice_type_2 import ProposerChoiceType2
from .proposer_spec_type_0 import ProposerSpecType0
from .proposer_spec_type_1 import ProposerSpecType1
from .proposer_spec_type_2 import ProposerSpecType2
from .proposer_spec_type_3 import ProposerSpecType3
from .purpose import Purpose
from .reader import Reader
from .record_request import RecordRequest
from .register_domain import RegisterDomain
from .result_row import ResultRow
from .result_row_initial_state import ResultRowInitialState
from .results_document import ResultsDocument
from .results_document_model_sets import ResultsDocumentModelSets
from .resume_experiment import ResumeExperiment
from .resume_run import ResumeRun
from .revoked import Revoked
from .rollout_policy import RolloutPolicy
from .run_link import RunLink
from .run_list import RunList
from .run_recording import RunRecording
from .run_request import RunRequest
from .run_settings import RunSettings
from .run_state import RunState
from .run_summary import RunSummary
from .run_summary_kinds import RunSummaryKinds
from .session_list import SessionList
from .session_spec import SessionSpec
from .session_view import SessionView
from .simulate_reset import SimulateReset
from .simulate_step import SimulateStep
from .simulated_reset import SimulatedReset
from .simulated_step import SimulatedStep
from .site_report import SiteReport
from .split import Split
from .split_view import SplitView
from .step import Step
from .step_answer import StepAnswer
from .step_input import StepInput
from .step_record import StepRecord
from .step_view import StepView
from .submit_program import SubmitProgram
from .summary_row import SummaryRow
from .table_stat import TableStat
from .token_usage import TokenUsage
from .uncovered_sample import UncoveredSample
from .uncovered_sample_condition import UncoveredSampleCondition
from .unexplained import Unexplained
from .unfittable import Unfittable
from .user_list import UserList
from .user_view import UserView
from .weighted_outcome import WeightedOutcome
from .weighted_state import WeightedState
from .work_row import WorkRow
from .world_request import WorldRequest
from .y_axis import YAxis

__all__ = (
    "AddEpisodes",
    "Area",
    "AssembleModelSet",
    "AssembleModelSetPrograms",
    "BeliefSearchPlanner",
    "BeliefSearchPlannerKind",
    "BeliefSearchSettings",
    "BeliefSummary",
    "Category",
    "CellState",
    "CellStatus",
    "Change",
    "ChangeAction",
    "Code",
    "Counterexample",
    "CounterexampleCondition",
    "CoverageAnswer",
    "CoverageStat",
    "CreateDataset",
    "CreateSession",
    "DatasetList",
    "DatasetView",
    "Deleted",
    "DemoSpec",
    "Dependents",
    "DistributionAnswer",
    "DistributionMethod",
    "DistributionRequest",
    "DistributionRequestCondition",
    "DomainList",
    "DomainMethods",
    "DomainView",
    "DomainViewSamplesPerConditionType0",
    "DrawMethod",
    "EpisodeEvidenceAnswer",
    "EpisodeTime",
    "EpisodeView",
    "ErrorBody",
    "EvidenceAnswer",
    "EvidenceRequest",
    "EvidenceRequestEpisodesItemItem",
    "EvidenceRequestKinds",
    "ExchangeList",
    "ExchangeView",
    "ExperimentList",
    "ExperimentRequest",
    "ExperimentStatus",
    "Fallback",
    "FilterMethod",
    "FilterReport",
    "FitReport",
    "FitRequest",
    "FitSettings",
    "KindSummary",
    "LearningTime",
    "LikelihoodChange",
    "LookaheadPlanner",
    "LookaheadPlannerKind",
    "LookaheadSettings",
    "Mark",
    "Message",
    "Method",
    "ModelKind",
    "ModelOutcome",
    "ModelSetList",
    "ModelSetProgram",
    "ModelSetView",
    "ModelSetViewPrograms",
    "NodeList",
    "NodeStat",
    "NodeView",
    "Normalizer",
    "ObservedStep",
    "Outcome",
    "OutcomeShare",
    "Picture",
    "Place",
    "PlanAnswer",
    "PlannerKind",
    "PlannerPreset",
    "PlannerSettings",
    "PlanningReport",
    "Policy",
    "PomcpPlanner",
    "PomcpPlannerKind",
    "PomcpSettings",
    "ProgramList",
    "ProgramView",
    "ProposerChoiceType0",
    "ProposerChoiceType1",
    "ProposerChoiceType2",
    "ProposerSpecType0",
    "ProposerSpecType1",
    "ProposerSpecType2",
    "ProposerSpecType3",
    "Purpose",
    "Reader",
    "RecordRequest",
    "RegisterDomain",
    "ResultRow",
    "ResultRowInitialState",
    "ResultsDocument",
    "ResultsDocumentModelSets",
    "ResumeExperiment",
    "ResumeRun",
    "Revoked",
    "RolloutPolicy",
    "RunLink",
    "RunList",
    "RunRecording",
    "RunRequest",
    "RunSettings",
    "RunState",
    "RunSummary",
    "RunSummaryKinds",
    "SessionList",
    "SessionSpec",
    "SessionView",
    "SimulatedReset",
    "SimulatedStep",
    "SimulateReset",
    "SimulateStep",
    "SiteReport",
    "Split",
    "SplitView",
    "Step",
    "StepAnswer",
    "StepInput",
    "StepRecord",
    "StepView",
    "SubmitProgram",
    "SummaryRow",
    "TableStat",
    "TokenUsage",
    "UncoveredSample",
    "UncoveredSampleCondition",
    "Unexplained",
    "Unfittable",
    "UserList",
    "UserView",
    "WeightedOutcome",
    "WeightedState",
    "WorkRow",
    "WorldRequest",
    "YAxis",
)
