"""The outcome layout: the one place that says where each outcome value is."""
import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj.envs import planar_spec as P
from hacob_mj.envs.layout import OutcomeLayout

SMALL = OutcomeLayout(sample_steps=(1, 4), sampled=("p_x", "p_y", "g"), final=("q_z", "n"))


def test_indices_spans_and_vector():
    assert SMALL.n_samples == 2 and SMALL.dim == 8
    assert [SMALL.index("p_x", 0), SMALL.index("p_x", -1), SMALL.index("g", 1)] == [0, 1, 5]
    assert [SMALL.index("q_z"), SMALL.index("n"), SMALL.last("p_y"), SMALL.last("n")] == [6, 7, 3, 7]
    assert SMALL.span("p_y", "g") == slice(2, 6) and SMALL.span("g", "q_z") == slice(4, 7)
    assert SMALL.final_xy("p") == (1, 3)
    np.testing.assert_array_equal(SMALL.vector({"p_x": 1, "p_y": 2, "g": 3, "q_z": 4, "n": 5}),
                                  [1, 1, 2, 2, 3, 3, 4, 5])
    assert [SMALL.split(n) for n in ("p_x", "q_z", "g", "stick1_y", "box_2")] == [
        ("p", 0), ("q", 2), ("g", None), ("stick1", 1), ("box_2", None)]


def test_assemble_puts_each_channel_in_its_place():
    values = {"p_x": np.array([[1, 2]]), "p_y": np.array([[3, 4]]), "g": np.array([[5, 6]]),
              "q_z": np.array([7]), "n": np.array([8])}
    np.testing.assert_array_equal(SMALL.assemble(values), [[1, 2, 3, 4, 5, 6, 7, 8]])


def test_bad_names_and_layouts_are_errors():
    with pytest.raises(KeyError, match="no channel 'nope'"):
        SMALL.index("nope", 0)
    with pytest.raises(ValueError, match="say which sample"):
        SMALL.index("p_x")
    with pytest.raises(ValueError, match="final value"):
        SMALL.index("n", 0)
    with pytest.raises(IndexError):
        SMALL.index("p_x", 2)
    with pytest.raises(ValueError, match="comes before"):
        SMALL.span("g", "p_x")
    with pytest.raises(KeyError, match="no value for n"):
        SMALL.vector({"p_x": 1, "p_y": 2, "g": 3, "q_z": 4})
    with pytest.raises(ValueError, match="repeated"):
        OutcomeLayout((1,), ("a", "a"), ())
    with pytest.raises(ValueError, match="increase"):
        OutcomeLayout((4, 1), ("a",), ())


def test_the_planar_layout_is_design_section_3():
    spec = envs.spec("planar_tools")
    assert spec.layout is P.LAYOUT and P.LAYOUT.dim == spec.sensory_dim == 25
    assert P.LAYOUT.sample_steps == (15, 32, 49)
    # S_hand = 0:9, S_stick1 = 9:15, S_stick2 = 15:21, S_object = 21:23, S_boxes = 23:25
    assert {name: (sp.slice.start, sp.slice.stop) for name, sp in spec.spaces.items()} == {
        "hand": (0, 9), "stick1": (9, 15), "stick2": (15, 21), "object": (21, 23), "boxes": (23, 25)}
    # section 6: s[21] is ball x, s[11] and s[17] the magnets' final x; exploration reads
    # the final (x, y) of hand (s[2], s[5]), magnets (s[11], s[14]), (s[17], s[20]), ball
    assert [i for i, _ in spec.behaviour.object] == [21] and [i for i, _ in spec.behaviour.stick] == [11, 17]
    assert spec.exploration == {"hand": (2, 5), "stick_1": (11, 14), "stick_2": (17, 20), "object": (21, 22)}
    assert spec.box_index == 23
    np.testing.assert_array_equal(spec.sensory_low[[0, 9, 12, 21, 23, 24]], [-1, -1.5, 0, -2, 0, 0])
    np.testing.assert_array_equal(spec.sensory_high[[8, 11, 14, 22, 23, 24]], [1, 1.5, 1.5, 2, 10, 0.3])


def test_a_spec_whose_layout_disagrees_with_its_bounds_is_refused():
    import dataclasses
    spec = envs.spec("planar_tools")
    with pytest.raises(ValueError, match="8 values, its sensory bounds 25"):
        dataclasses.replace(spec, layout=SMALL)


def test_discrete_channels_are_sampled_channels_and_give_every_sample():
    from hacob_mj.envs import planar_spec as P
    assert sorted(P.LAYOUT.discrete_indices()) == [P.LAYOUT.index("gripper", k) for k in range(3)] == [6, 7, 8]
    with pytest.raises(ValueError, match="discrete channels \\['box'\\]"):
        OutcomeLayout(sample_steps=(1, 2), sampled=("hand_x",), final=("box",), discrete=("box",))


def test_stick_rest_values_are_the_rounded_rest_magnets():
    # the behaviour rule's stick rest values: each magnet's rest x rounded to 2 decimals,
    # as the authors' analysis used them; the 3-D world shares the sample steps
    assert P.STICK_REST_X == tuple(round(float(P.rest_magnet(i)[0]), 2) for i in range(len(P.STICKS)))
    assert P.STICK_REST_X == (-1.17, 0.96)
    assert [v for _, v in envs.spec("planar_tools").behaviour.stick] == [-1.17, 0.96]
    assert envs.spec("arm3d_tools").layout.sample_steps == P.LAYOUT.sample_steps
