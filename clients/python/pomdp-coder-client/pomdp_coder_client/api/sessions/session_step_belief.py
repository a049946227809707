from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.belief_summary import BeliefSummary
from ...models.error_body import ErrorBody
from ...types import UNSET, Unset
from typing import cast



def _get_kwargs(
    id: str,
    step: int,
    *,
    top: int | None | Unset = UNSET,

) -> dict[str, Any]:
    

    

    params: dict[str, Any] = {}

    json_top: int | None | Unset
    if isinstance(top, Unset):
        json_top = UNSET
    else:
        json_top = top
    params["top"] = json_top


    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}


    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/sessions/{id}/steps/{step}/belief".format(id=quote(str(id), safe=""),step=quote(str(step), safe=""),),
        "params": params,
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> BeliefSummary | ErrorBody | None:
    if response.status_code == 200:
        response_200 = BeliefSummary.from_dict(response.json())



        return response_200

    if response.status_code == 404:
        response_404 = ErrorBody.from_dict(response.json())



        return response_404

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[BeliefSummary | ErrorBody]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: str,
    step: int,
    *,
    client: AuthenticatedClient | Client,
    top: int | None | Unset = UNSET,

) -> Response[BeliefSummary | ErrorBody]:
    """ The belief step `step` left (the belief after it, as stored with the step), in the same shape
    as the current belief. A step that ended the episode left the belief as it was.

    Args:
        id (str):
        step (int):
        top (int | None | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[BeliefSummary | ErrorBody]
     """


    kwargs = _get_kwargs(
        id=id,
step=step,
top=top,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    id: str,
    step: int,
    *,
    client: AuthenticatedClient | Client,
    top: int | None | Unset = UNSET,

) -> BeliefSummary | ErrorBody | None:
    """ The belief step `step` left (the belief after it, as stored with the step), in the same shape
    as the current belief. A step that ended the episode left the belief as it was.

    Args:
        id (str):
        step (int):
        top (int | None | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        BeliefSummary | ErrorBody
     """


    return sync_detailed(
        id=id,
step=step,
client=client,
top=top,

    ).parsed

async def asyncio_detailed(
    id: str,
    step: int,
    *,
    client: AuthenticatedClient | Client,
    top: int | None | Unset = UNSET,

) -> Response[BeliefSummary | ErrorBody]:
    """ The belief step `step` left (the belief after it, as stored with the step), in the same shape
    as the current belief. A step that ended the episode left the belief as it was.

    Args:
        id (str):
        step (int):
        top (int | None | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[BeliefSummary | ErrorBody]
     """


    kwargs = _get_kwargs(
        id=id,
step=step,
top=top,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    id: str,
    step: int,
    *,
    client: AuthenticatedClient | Client,
    top: int | None | Unset = UNSET,

) -> BeliefSummary | ErrorBody | None:
    """ The belief step `step` left (the belief after it, as stored with the step), in the same shape
    as the current belief. A step that ended the episode left the belief as it was.

    Args:
        id (str):
        step (int):
        top (int | None | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        BeliefSummary | ErrorBody
     """


    return (await asyncio_detailed(
        id=id,
step=step,
client=client,
top=top,

    )).parsed
