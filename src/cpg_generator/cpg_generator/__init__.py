"""Central pattern generators for biped hip and knee pitch (thesis chapters 4-5, appendix A).

Pure core (numpy + yaml, no ROS): Matsuoka neurons and networks of chapter 4
(:mod:`.matsuoka_networks`), the four-oscillator Matsuoka CPG (:mod:`.matsuoka`), Van der Pol
oscillators and their four-oscillator CPG (:mod:`.van_der_pol`), the online rhythm estimate
(:mod:`.frequency_tracker`), oscillation conditions (:mod:`.conditions`), trace analysis
(:mod:`.analysis`), parameter specs and presets (:mod:`.params`), a Matsuoka CPG asked for by
its frequency and amplitudes (:mod:`.rhythm`), and the ``oscillator_lab`` command line tool
(:mod:`.oscillator_lab`).
"""

from .conditions import OscillationConditionWarning
from .factory import cpg_from_preset, create_cpg
from .matsuoka import MAX_STEP_DT, CpgDivergedError, MatsuokaCpg
from .matsuoka_networks import (
    MatsuokaNetwork,
    MatsuokaNeuron,
    four_neuron_network,
    two_neuron_oscillator,
)
from .params import (
    CPG_JOINT_NAMES,
    PARAMETER_SPECS,
    MatsuokaCpgParams,
    VanDerPolCpgParams,
    load_params_file,
    load_preset,
    preset_path,
    validate_parameter,
)
from .van_der_pol import VanDerPolCpg, VanDerPolOscillator

__all__ = [
    'CPG_JOINT_NAMES',
    'MAX_STEP_DT',
    'PARAMETER_SPECS',
    'CpgDivergedError',
    'MatsuokaCpg',
    'MatsuokaCpgParams',
    'MatsuokaNetwork',
    'MatsuokaNeuron',
    'OscillationConditionWarning',
    'VanDerPolCpg',
    'VanDerPolCpgParams',
    'VanDerPolOscillator',
    'cpg_from_preset',
    'create_cpg',
    'four_neuron_network',
    'load_params_file',
    'load_preset',
    'preset_path',
    'two_neuron_oscillator',
    'validate_parameter',
]
