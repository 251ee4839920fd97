"""Online OpenStreetMap queries through osmnx: the host probe, the offline path, one-line errors."""

from __future__ import annotations

import contextlib
import os
import socket
import threading
import time
import urllib.parse
import urllib.request
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

from .._optional import require
from ..errors import InvalidParameterError, NetworkError, SourceUnavailableError

if TYPE_CHECKING:
    import networkx as nx


__all__ = ["PROBE_ENV", "PROBE_TIMEOUT"]

#: Seconds the online sources wait for OpenStreetMap's hosts (Overpass, and Nominatim for a
#: place) to accept a TCP connection before querying them; unreachable, they fail at once.
PROBE_TIMEOUT = 3.0

#: Environment variable naming the ``host:port`` pairs probed instead (comma-separated), e.g.
#: ``127.0.0.1:9`` to force the offline path; ``off`` skips the probe.
PROBE_ENV = "OOPGIS_OSM_PROBE"

# where osmnx's requests go once the probe has failed: nothing listens there
_NOWHERE = "http://127.0.0.1:9"

_OFFLINE_HINT = (
    "work offline with --osm-file FILE (an .osm, .osm.bz2 or .osm.pbf extract) or --graphml FILE"
)


# the osmnx helpers of oopgis.sources.osm too (which imports them from here)
def _osmnx():
    return require("osmnx", extra="osm", feature="an OpenStreetMap network")


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return (text[0] if text else type(exc).__name__)[:300]


@contextlib.contextmanager
def _settings(**values: Any) -> Iterator[None]:
    """Temporarily set ``osmnx.settings`` attributes (restored afterwards)."""
    ox = _osmnx()
    old = {k: getattr(ox.settings, k) for k in values}
    try:
        for k, v in values.items():
            setattr(ox.settings, k, v)
        yield
    finally:
        for k, v in old.items():
            setattr(ox.settings, k, v)


def _online(
    func, args: tuple, kwargs: dict, what: str, cache_folder, *, nominatim: bool = False
) -> nx.MultiDiGraph:
    """Call an osmnx downloader; network failures become one-line oopgis errors.

    The hosts are probed first (:func:`_unreachable`). When one does not answer, osmnx still
    answers from its cache, but every request it would send goes to an address where nothing
    listens, without Overpass's rate-limit pause (60 s when its status page is unreachable):
    a query not in the cache fails at once.
    """
    import requests

    ox = _osmnx()
    extra: dict[str, Any] = {} if cache_folder is None else {"cache_folder": str(cache_folder)}
    dead = _unreachable(_probe_targets(ox, nominatim), PROBE_TIMEOUT)
    if dead is not None:
        request_kw = dict(ox.settings.requests_kwargs)
        request_kw["proxies"] = {"http": _NOWHERE, "https": _NOWHERE}
        # requests_timeout stays: osmnx writes it into the Overpass query, the cache key
        extra.update(overpass_rate_limit=False, requests_kwargs=request_kw)
    try:
        with _settings(**extra):
            return func(*args, **kwargs)
    except requests.exceptions.RequestException as exc:
        why = type(exc).__name__ if dead is None else f"{dead} does not answer"
        msg = f"cannot reach OpenStreetMap (Nominatim/Overpass) for {what}: {why}; {_OFFLINE_HINT}"
        raise SourceUnavailableError(msg) from None
    # osmnx raises it from its queries but exposes it only in its private _errors module
    except ox._errors.InsufficientResponseError as exc:  # noqa: SLF001 - (osmnx<3 pinned)
        msg = f"OpenStreetMap returned no street network for {what}: {_first_line(exc)}"
        raise NetworkError(msg) from None
    except (ValueError, TypeError) as exc:
        msg = f"osmnx refused the query for {what}: {_first_line(exc)}"
        raise InvalidParameterError(msg) from None


def _probe_targets(ox: Any, nominatim: bool) -> list[tuple[str, int]]:
    """Return the ``(host, port)`` pairs to probe before an online query.

    :data:`PROBE_ENV`'s when set; else Overpass's (and Nominatim's for a place), or the proxy
    that requests would go through.
    """
    env = os.environ.get(PROBE_ENV, "").strip()
    if env.lower() == "off":
        return []
    if env:
        return [_host_port(v.strip()) for v in env.split(",") if v.strip()]
    urls = [ox.settings.overpass_url] + ([ox.settings.nominatim_url] if nominatim else [])
    proxies = dict(urllib.request.getproxies())
    proxies.update(ox.settings.requests_kwargs.get("proxies") or {})
    targets = []
    for url in urls:
        parts = urllib.parse.urlsplit(url)
        proxy = proxies.get(parts.scheme)
        if proxy and not urllib.request.proxy_bypass(parts.hostname or ""):
            parts = urllib.parse.urlsplit(proxy if "//" in proxy else "//" + proxy)
        if parts.hostname:
            default = 443 if parts.scheme == "https" else 80
            targets.append((parts.hostname, parts.port or default))
    return list(dict.fromkeys(targets))


def _host_port(text: str) -> tuple[str, int]:
    host, _, port = text.rpartition(":")
    try:
        return host.strip("[]"), int(port)
    except ValueError:
        msg = f"{PROBE_ENV} must be 'host:port[,host:port...]' or 'off', got {text!r}"
        raise InvalidParameterError(msg) from None


def _unreachable(targets: list[tuple[str, int]], timeout: float) -> str | None:
    """Return the first ``"host:port"`` not accepting a TCP connection within ``timeout``.

    The probes run in daemon threads, so a name lookup that hangs is bounded too.
    """
    answered: dict[tuple[str, int], bool] = {}

    def probe(target: tuple[str, int]) -> None:
        try:
            socket.create_connection(target, timeout=timeout).close()
        except OSError:
            answered[target] = False
        else:
            answered[target] = True

    threads = [threading.Thread(target=probe, args=(t,), daemon=True) for t in targets]
    for thread in threads:
        thread.start()
    deadline = time.monotonic() + timeout
    for thread in threads:
        thread.join(max(0.0, deadline - time.monotonic()))
    return next((f"{h}:{p}" for h, p in targets if not answered.get((h, p), False)), None)
