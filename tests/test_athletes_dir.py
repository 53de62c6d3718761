"""Where the live app looks for athlete files (rcmodel.inputs.config.athletes_dir)."""

from rcmodel.inputs import config


def test_environment_variable_comes_first(tmp_path, monkeypatch):
    monkeypatch.setenv(config.ATHLETES_ENV, str(tmp_path / "mine"))
    (tmp_path / "data" / "athletes").mkdir(parents=True)
    assert config.athletes_dir(cwd=tmp_path) == tmp_path / "mine"


def test_data_athletes_of_the_folder_or_a_parent(tmp_path, monkeypatch):
    monkeypatch.delenv(config.ATHLETES_ENV, raising=False)
    (tmp_path / "data" / "athletes").mkdir(parents=True)
    (tmp_path / "book" / "deep").mkdir(parents=True)
    assert config.athletes_dir(cwd=tmp_path) == tmp_path / "data" / "athletes"
    found = config.athletes_dir(cwd=tmp_path / "book" / "deep")
    assert found.resolve() == (tmp_path / "data" / "athletes").resolve()


def test_falls_back_to_the_package_copy(tmp_path, monkeypatch):
    monkeypatch.delenv(config.ATHLETES_ENV, raising=False)
    got = config.athletes_dir(cwd=tmp_path)      # no data/athletes up to / (tmp is outside)
    assert got == config.ATHLETES_DIR and (got / "paper.yaml").is_file()
