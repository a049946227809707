from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.error_body import ErrorBody
from ...models.resume_run import ResumeRun
from ...models.run_summary import RunSummary
from typing import cast



def _get_kwargs(
    id: str,
    *,
    body: ResumeRun,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/learning-runs/{id}/resume".format(id=quote(str(id), safe=""),),
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> ErrorBody | RunSummary | None:
    if response.status_code == 202:
        response_202 = RunSummary.from_dict(response.json())



        return response_202

    if response.status_code == 404:
        response_404 = ErrorBody.from_dict(response.json())



        return response_404

    if response.status_code == 409:
        response_409 = ErrorBody.from_dict(response.json())



        return response_409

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
    id: str,
    *,
    client: AuthenticatedClient | Client,
    body: ResumeRun,

) -> Response[ErrorBody | RunSummary]:
    """ Resume a run that stopped at its token budget (state `budget_exhausted`) or by a failure,
    optionally with a larger budget: it goes on from where it stopped, every answered exchange
    reused, never asked again.

    Args:
        id (str):
        body (ResumeRun): `POST /v1/learning-runs/{id}/resume`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ErrorBody | RunSummary]
     """


    kwargs = _get_kwargs(
        id=id,
body=body,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    body: ResumeRun,

) -> ErrorBody | RunSummary | None:
    """ Resume a run that stopped at its token budget (state `budget_exhausted`) or by a failure,
    optionally with a larger budget: it goes on from where it stopped, every answered exchange
    reused, never asked again.

    Args:
        id (str):
        body (ResumeRun): `POST /v1/learning-runs/{id}/resume`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ErrorBody | RunSummary
     """


    return sync_detailed(
        id=id,
client=client,
body=body,

    ).parsed

async def asyncio_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    body: ResumeRun,

) -> Response[ErrorBody | RunSummary]:
    """ Resume a run that stopped at its token budget (state `budget_exhausted`) or by a failure,
    optionally with a larger budget: it goes on from where it stopped, every answered exchange
    reused, never asked again.

    Args:
        id (str):
        body (ResumeRun): `POST /v1/learning-runs/{id}/resume`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ErrorBody | RunSummary]
     """


    kwargs = _get_kwargs(
        id=id,
body=body,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    body: ResumeRun,

) -> ErrorBody | RunSummary | None:
    """ Resume a run that stopped at its token budget (state `budget_exhausted`) or by a failure,
    optionally with a larger budget: it goes on from where it stopped, every answered exchange
    reused, never asked again.

    Args:
        id (str):
        body (ResumeRun): `POST /v1/learning-runs/{id}/resume`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ErrorBody | RunSummary
     """


    return (await asyncio_detailed(
        id=id,
client=client,
body=body,

    )).parsed
