"""The browser's state machine, without a window."""
from __future__ import annotations

import pytest

from compositor.errors import UsageError
from compositor.ssao.choices import SampleChoices
from compositor.viewer.state import ViewerState

CHOICES = SampleChoices(techniques=["HemisphereMC", "Crytek", "HorizonBased"],
                        filters=["NoFilter", "BoxFilter"],
                        debug_views=["ShowDepth", "ShowNormals"], has_gbuffer=True,
                        has_modulate=True)


def make(**kw) -> ViewerState:
    return ViewerState.initial(CHOICES, ["cornell", "nave"], "cornell", **kw)


def test_initial_state_is_the_sample_default():
    s = make()
    assert (s.technique, s.filter, s.modulate, s.debug_view) == ("HemisphereMC", "NoFilter",
                                                                 False, None)
    assert s.chain_label == "SSAO/HemisphereMC/NoFilter"
    assert s.chain_key() == ("sample", "HemisphereMC", "NoFilter", False)


def test_unknown_names_are_usage_errors():
    with pytest.raises(UsageError, match="unknown technique 'Nope'.*HemisphereMC, Crytek"):
        make(technique="Nope")
    with pytest.raises(UsageError, match="unknown filter"):
        make(filter="Gauss")
    with pytest.raises(UsageError, match="unknown debug view"):
        make(debug_view="ShowUV")
    with pytest.raises(UsageError, match="unknown scene 'moon'"):
        ViewerState.initial(CHOICES, ["cornell"], "moon")
    with pytest.raises(UsageError, match="no SSAO sample.*--chain"):
        ViewerState.initial(SampleChoices(), ["cornell"], "cornell")


def test_cycling_wraps_both_ways():
    s = make()
    s.cycle_technique()
    assert s.technique == "Crytek"
    s.cycle_technique(-1)
    s.cycle_technique(-1)
    assert s.technique == "HorizonBased"
    s.cycle_filter()
    s.cycle_filter()
    assert s.filter == "NoFilter"


def test_debug_views_cycle_through_off():
    s = make()
    seen = []
    for _ in range(3):
        s.cycle_debug_view()
        seen.append(s.debug_view)
    assert seen == ["ShowDepth", "ShowNormals", None]
    s.cycle_debug_view(-1)
    assert s.debug_view == "ShowNormals"
    assert s.chain_label == "SSAO/GBuffer/ShowNormals"
    assert s.chain_key() == ("debug", "ShowNormals")
    s.cycle_technique()            # a technique leaves the debug view
    assert s.debug_view is None and s.chain_key()[0] == "sample"


def test_modulate_only_when_the_scripts_have_it():
    s = make()
    s.toggle_modulate()
    assert s.modulate and s.chain_label.endswith("+Modulate")
    s2 = ViewerState.initial(SampleChoices(["A"], ["F"], [], True, False), ["x"], "x")
    s2.toggle_modulate()
    assert not s2.modulate


def test_custom_chain_until_the_sample_is_asked_for():
    s = make(custom_chain="B&W,Blur")
    assert s.chain_key() == ("custom", "B&W,Blur") and s.chain_label == "B&W,Blur"
    s.toggle_vsync()                # unrelated keys keep the custom chain
    assert s.custom_chain == "B&W,Blur"
    s.cycle_filter()
    assert s.custom_chain is None and s.filter == "BoxFilter"


def test_custom_chain_without_a_sample_stays():
    s = ViewerState.initial(SampleChoices(), ["x"], "x", custom_chain="B&W")
    s.cycle_technique()
    s.cycle_debug_view()
    assert s.custom_chain == "B&W" and s.debug_view is None


def test_scene_changes_ask_for_the_scenes_camera():
    s = make()
    s.cycle_scene()
    assert s.scene == "nave" and s.camera_reset_requested
    s.camera_reset_requested = False
    s.set_scene("nave")
    assert not s.camera_reset_requested
    s.cycle_scene()
    assert s.scene == "cornell"


def test_parameters_count_changes_only():
    s = make()
    s.set_param("cLambda", 2.0)
    v = s.params_version
    s.set_param("cLambda", 2.0)
    assert s.params_version == v
    s.set_param("cDirection", [1.0, 0.0])
    assert s.params["cDirection"] == (1.0, 0.0) and s.params_version == v + 1
    s.reset_params({"cLambda": 5.0})
    assert s.params["cLambda"] == 5.0


def test_requests_and_toggles():
    s = make()
    s.request_screenshot()
    s.request_screenshot()
    assert s.screenshot_requests == 2
    s.toggle_ui()
    s.toggle_help()
    s.toggle_vsync()
    assert (s.show_ui, s.show_help, s.vsync) == (False, True, False)
    s.set_timing("off")
    assert s.timing == "off"
    with pytest.raises(UsageError):
        s.set_timing("sometimes")
    s.resize(320, 200)
    assert s.size == (320, 200)
    s.request_quit()
    assert s.quit_requested


def test_new_scripts_keep_what_still_exists():
    s = make(technique="Crytek", debug_view="ShowNormals")
    s.modulate = True
    s.update_choices(SampleChoices(["Crytek", "Mine"], ["BoxFilter"], ["ShowDepth"], True, False))
    assert s.technique == "Crytek" and s.filter == "BoxFilter"
    assert s.debug_view is None and s.modulate is False
    s.update_choices(SampleChoices(["Mine"], ["BoxFilter"], [], True, True))
    assert s.technique == "Mine"


def test_the_chain_picker_and_c_cycle_every_chain_and_the_sample_comes_back():
    chains = ["Mine/Chain", "B&W", "SSAO/GBuffer"]
    s = make(chains=chains)
    assert s.is_sample and s.chains == chains
    s.cycle_chain()                                  # from the sample: the first chain
    assert s.custom_chain == "Mine/Chain" and s.chain_key() == ("custom", "Mine/Chain")
    s.cycle_chain(-1)
    assert s.custom_chain == "SSAO/GBuffer"          # wraps
    s.set_chain("Nope")                              # not a chain of the scripts: ignored
    assert s.custom_chain == "SSAO/GBuffer"
    s.set_chain("B&W")
    assert s.chain_label == "B&W"
    s.cycle_technique()                              # the preset's keys go back to it
    assert s.is_sample


def test_without_the_sample_it_starts_on_the_first_chain():
    s = ViewerState.initial(SampleChoices(), ["x"], "x", chains=["A", "B"])
    assert s.custom_chain == "A"
    s.update_choices(SampleChoices(), ["B", "C"])
    assert s.chains == ["B", "C"] and s.custom_chain == "A"   # its build error will say so
