"""Results files name the CPU kind that made them (seeded runs repeat on one kind, not across)."""
from mhc_core.machine import describe
from mhc_core.training.networks import native_bf16


def test_the_machine_description_names_the_cpu_and_its_numeric_paths():
    d = describe()
    assert isinstance(d["cpu"], str) and d["cpu"]
    assert d["cpus"] >= 1
    assert d["native_bf16"] is native_bf16()
    assert d["torch_cpu_capability"] and d["mujoco"] and d["numpy"] and d["torch"]
