from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.error_body import ErrorBody
from ...models.run_request import RunRequest
from ...models.run_summary import RunSummary
from typing import cast



def _get_kwargs(
    *,
    body: RunRequest,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/learning-runs",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> ErrorBody | RunSummary | None:
    if response.status_code == 201:
        response_201 = RunSummary.from_dict(response.json())



        return response_201

    if response.status_code == 404:
        response_404 = ErrorBody.from_dict(response.json())



        return response_404

    if response.status_code == 422:
        response_422 = ErrorBody.from_dict(response.json())



        return response_422

    if response.status_code == 429:
        response_429 = ErrorBody.from_dict(response.json())



        return response_429

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[ErrorBody | RunSummary]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: RunRequest,

) -> Response[ErrorBody | RunSummary]:
    """ Start a learning run: `{"dataset_id", "kinds", "proposer": "openai" | "tabular" | {"scripted": TEXT}
    | {"replay": RUN}, "budget", "smoothing", "seed", "continue_from"}`; on an observation-only dataset
    also `"floor"` and `"given"` (without `given`, the four kinds are learned jointly, in one tree named
    `all`).

    Args:
        body (RunRequest): What starts a run. JSON:
            `{"dataset_id": "…", "kinds": ["observation"], "proposer": "openai", "budget": 25,
              "smoothing": 25.0, "seed": 0, "continue_from": null}`; everything but `dataset_id` is
            optional (a replay needs no dataset: it takes the replayed run's data, kinds, budget,
            smoothing and seed; a continuation defaults to the continued run's dataset and kinds).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ErrorBody | RunSummary]
     """


    kwargs = _get_kwargs(
        body=body,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    *,
    client: AuthenticatedClient | Client,
    body: RunRequest,

) -> ErrorBody | RunSummary | None:
    """ Start a learning run: `{"dataset_id", "kinds", "proposer": "openai" | "tabular" | {"scripted": TEXT}
    | {"replay": RUN}, "budget", "smoothing", "seed", "continue_from"}`; on an observation-only dataset
    also `"floor"` and `"given"` (without `given`, the four kinds are learned jointly, in one tree named
    `all`).

    Args:
        body (RunRequest): What starts a run. JSON:
            `{"dataset_id": "…", "kinds": ["observation"], "proposer": "openai", "budget": 25,
              "smoothing": 25.0, "seed": 0, "continue_from": null}`; everything but `dataset_id` is
            optional (a replay needs no dataset: it takes the replayed run's data, kinds, budget,
            smoothing and seed; a continuation defaults to the continued run's dataset and kinds).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ErrorBody | RunSummary
     """


    return sync_detailed(
        client=client,
body=body,

    ).parsed

async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: RunRequest,

) -> Response[ErrorBody | RunSummary]:
    """ Start a learning run: `{"dataset_id", "kinds", "proposer": "openai" | "tabular" | {"scripted": TEXT}
    | {"replay": RUN}, "budget", "smoothing", "seed", "continue_from"}`; on an observation-only dataset
    also `"floor"` and `"given"` (without `given`, the four kinds are learned jointly, in one tree named
    `all`).

    Args:
        body (RunRequest): What starts a run. JSON:
            `{"dataset_id": "…", "kinds": ["observation"], "proposer": "openai", "budget": 25,
              "smoothing": 25.0, "seed": 0, "continue_from": null}`; everything but `dataset_id` is
            optional (a replay needs no dataset: it takes the replayed run's data, kinds, budget,
            smoothing and seed; a continuation defaults to the continued run's dataset and kinds).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ErrorBody | RunSummary]
     """


    kwargs = _get_kwargs(
        body=body,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: RunRequest,

) -> ErrorBody | RunSummary | None:
    """ Start a learning run: `{"dataset_id", "kinds", "proposer": "openai" | "tabular" | {"scripted": TEXT}
    | {"replay": RUN}, "budget", "smoothing", "seed", "continue_from"}`; on an observation-only dataset
    also `"floor"` and `"given"` (without `given`, the four kinds are learned jointly, in one tree named
    `all`).

    Args:
        body (RunRequest): What starts a run. JSON:
            `{"dataset_id": "…", "kinds": ["observation"], "proposer": "openai", "budget": 25,
              "smoothing": 25.0, "seed": 0, "continue_from": null}`; everything but `dataset_id` is
            optional (a replay needs no dataset: it takes the replayed run's data, kinds, budget,
            smoothing and seed; a continuation defaults to the continued run's dataset and kinds).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ErrorBody | RunSummary
     """


    return (await asyncio_detailed(
        client=client,
body=body,

    )).parsed
