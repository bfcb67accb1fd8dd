"""occloop.Volume, read_occupancy and Dataset against the real fixtures, read with numpy and json."""
import json

import numpy as np
import pytest

import occloop
from conftest import fixture


def test_occ3d_labels_and_masks_are_the_files_arrays_indexed_x_y_z():
    path = fixture("occ3d-1frame") / "labels.npz"
    volume = occloop.read_occupancy(path)
    raw = np.load(path)
    assert volume.labels.shape == (200, 200, 16)
    assert volume.spec["dims"] == [200, 200, 16]
    assert volume.scheme == "occ3d"
    np.testing.assert_array_equal(volume.labels, raw["semantics"])
    np.testing.assert_array_equal(volume.mask_camera, raw["mask_camera"])
    counts = volume.class_counts()
    assert sum(counts) == 200 * 200 * 16
    assert counts == list(np.bincount(raw["semantics"].ravel(), minlength=len(counts)))


def test_labels_are_a_view_of_the_volume_not_a_copy():
    volume = occloop.read_occupancy(fixture("occ3d-1frame") / "labels.npz")
    labels = volume.labels
    before = volume.class_counts()
    old = int(labels[10, 20, 3])
    new = 1 if old != 1 else 2
    labels[10, 20, 3] = new
    after = volume.class_counts()
    assert after[old] == before[old] - 1 and after[new] == before[new] + 1
    del volume  # the array keeps the volume alive
    assert labels[10, 20, 3] == new


def test_a_volume_from_numpy_round_trips_and_a_wrong_shape_is_refused():
    labels = np.zeros((200, 200, 16), dtype=np.uint8)
    labels[5, 7, 2] = 4
    volume = occloop.Volume.from_labels(labels, grid="openocc_v1")
    np.testing.assert_array_equal(volume.labels, labels)
    assert volume.label_name(4) == volume.label_name(int(volume.labels[5, 7, 2]))
    with pytest.raises(ValueError, match=r"\(200, 200, 16\) of openocc_v1"):
        occloop.Volume.from_labels(np.zeros((200, 200, 15), dtype=np.uint8))


def test_dataset_boxes_are_the_annotation_table_in_the_global_frame():
    root = fixture("nuscenes-1frame")
    ds = occloop.Dataset(root, "v1.0-mini")
    assert [s["name"] for s in ds.scenes()] == ["scene-fixture"]
    samples = ds.samples("scene-fixture")
    assert [s["token"] for s in samples] == ["ca9a282c9e77460f8360f564131a8af5"]
    table = json.loads((root / "v1.0-mini" / "sample_annotation.json").read_text())
    rows = {r["token"]: r for r in table if r["sample_token"] == samples[0]["token"]}
    boxes = ds.boxes(samples[0]["token"], frame="global")
    assert len(rows) == 68 and boxes["center"].shape == (68, 3) and len(boxes["token"]) == 68
    for k, token in enumerate(boxes["token"]):
        np.testing.assert_allclose(boxes["center"][k], rows[token]["translation"])
        w, l, h = rows[token]["size"]
        np.testing.assert_allclose(boxes["size"][k], [l, w, h])
    ego = ds.boxes(samples[0]["token"], frame="ego")
    assert np.abs(ego["center"][:, :2]).max() < 80  # near the ego, unlike the global frame
    assert not np.allclose(ego["center"], boxes["center"])


def test_dataset_errors_name_what_is_wrong(tmp_path):
    with pytest.raises(Exception, match=str(tmp_path / "nowhere")):
        occloop.Dataset(tmp_path / "nowhere", "v1.0-mini")
    ds = occloop.Dataset(fixture("nuscenes-1frame"), "v1.0-mini")
    with pytest.raises(occloop.DatasetError, match="scene-none"):
        ds.samples("scene-none")
    with pytest.raises(ValueError, match="one of global, ego, sensor"):
        ds.boxes(ds.samples()[0]["token"], frame="lidar")
