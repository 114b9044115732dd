"""The browser's state machine, without a window."""
from __future__ import annotations

import pytest

from compositor.errors import UsageError
from compositor.ssao.choices import SampleChoices
from compositor.viewer.ssao_preset import SsaoPicks
from compositor.viewer.state import ViewerState

CHOICES = SampleChoices(techniques=["HemisphereMC", "Crytek", "HorizonBased"],
                        filters=["NoFilter", "BoxFilter"],
                        debug_views=["ShowDepth", "ShowNormals"], has_gbuffer=True,
                        has_modulate=True)


def make(choices: SampleChoices = CHOICES, scenes=("cornell", "nave"), scene="cornell", *,
         custom_chain=None, chains=(), **picks) -> ViewerState:
    """A state on the SSAO preset's picks (``picks``: technique=, filter=, ...)."""
    return ViewerState.initial(SsaoPicks.initial(choices, **picks), list(scenes), scene,
                               custom_chain=custom_chain, chains=chains)


def test_the_state_holds_no_preset_field():
    # the generic browser knows chains, parameters, the camera and view
    # options; technique, filter, modulate and debug view are the preset's
    from dataclasses import fields
    names = {f.name for f in fields(ViewerState)}
    assert not names & {"technique", "filter", "modulate", "debug_view", "choices"}
    s = ViewerState.initial(None, ["x"], "x", chains=["A"])
    assert s.chain_key() == ("custom", "A")
    s.pick("cycle_technique", 1)                  # no preset: its keys do nothing
    assert s.custom_chain == "A"


def test_initial_state_is_the_sample_default():
    s = make()
    p = s.picks
    assert (p.technique, p.filter, p.modulate, p.debug_view) == ("HemisphereMC", "NoFilter",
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
        make(scenes=["cornell"], scene="moon")
    with pytest.raises(UsageError, match="no SSAO sample.*--chain"):
        make(SampleChoices(), ["cornell"], "cornell")
    with pytest.raises(UsageError, match="no SSAO sample.*--chain"):
        make(SampleChoices(), ["cornell"], "cornell", chains=["A"], technique="Crytek")


def test_cycling_wraps_both_ways():
    s = make()
    s.pick("cycle_technique")
    assert s.picks.technique == "Crytek"
    s.pick("cycle_technique", -1)
    s.pick("cycle_technique", -1)
    assert s.picks.technique == "HorizonBased"
    s.pick("cycle_filter")
    s.pick("cycle_filter")
    assert s.picks.filter == "NoFilter"


def test_debug_views_cycle_through_off():
    s = make()
    seen = []
    for _ in range(3):
        s.pick("cycle_debug_view")
        seen.append(s.picks.debug_view)
    assert seen == ["ShowDepth", "ShowNormals", None]
    s.pick("cycle_debug_view", -1)
    assert s.picks.debug_view == "ShowNormals"
    assert s.chain_label == "SSAO/GBuffer/ShowNormals"
    assert s.chain_key() == ("debug", "ShowNormals")
    s.pick("cycle_technique")            # a technique leaves the debug view
    assert s.picks.debug_view is None and s.chain_key()[0] == "sample"


def test_modulate_only_when_the_scripts_have_it():
    s = make()
    s.pick("toggle_modulate")
    assert s.picks.modulate and s.chain_label.endswith("+Modulate")
    s2 = make(SampleChoices(["A"], ["F"], [], True, False), ["x"], "x")
    s2.pick("toggle_modulate")
    assert not s2.picks.modulate


def test_custom_chain_until_the_sample_is_asked_for():
    s = make(custom_chain="B&W,Blur")
    assert s.chain_key() == ("custom", "B&W,Blur") and s.chain_label == "B&W,Blur"
    s.toggle_vsync()                # unrelated keys keep the custom chain
    assert s.custom_chain == "B&W,Blur"
    s.pick("cycle_filter")
    assert s.custom_chain is None and s.picks.filter == "BoxFilter"


def test_custom_chain_without_a_sample_stays():
    s = make(SampleChoices(), ["x"], "x", custom_chain="B&W")
    s.pick("cycle_technique")
    s.pick("cycle_debug_view")
    assert s.custom_chain == "B&W" and s.picks.debug_view is None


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
    s.picks.modulate = True
    s.picks.update(SampleChoices(["Crytek", "Mine"], ["BoxFilter"], ["ShowDepth"], True, False))
    assert s.picks.technique == "Crytek" and s.picks.filter == "BoxFilter"
    assert s.picks.debug_view is None and s.picks.modulate is False
    s.picks.update(SampleChoices(["Mine"], ["BoxFilter"], [], True, True))
    assert s.picks.technique == "Mine"


def test_the_chain_picker_and_c_cycle_every_chain_and_the_sample_comes_back():
    chains = ["Mine/Chain", "B&W", "SSAO/GBuffer"]
    s = make(chains=chains)
    assert s.is_preset and s.chains == chains
    s.cycle_chain()                                  # from the sample: the first chain
    assert s.custom_chain == "Mine/Chain" and s.chain_key() == ("custom", "Mine/Chain")
    s.cycle_chain(-1)
    assert s.custom_chain == "SSAO/GBuffer"          # wraps
    s.set_chain("Nope")                              # not a chain of the scripts: ignored
    assert s.custom_chain == "SSAO/GBuffer"
    s.set_chain("B&W")
    assert s.chain_label == "B&W"
    s.pick("cycle_technique")                              # the preset's keys go back to it
    assert s.is_preset


def test_without_the_sample_it_starts_on_the_first_chain():
    s = make(SampleChoices(), ["x"], "x", chains=["A", "B"])
    assert s.custom_chain == "A"
    s.picks.update(SampleChoices())
    s.update_chains(["B", "C"])
    assert s.chains == ["B", "C"] and s.custom_chain == "A"   # its build error will say so
