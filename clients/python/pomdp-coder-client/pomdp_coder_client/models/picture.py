from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.y_axis import YAxis
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.area import Area
  from ..models.category import Category
  from ..models.code import Code
  from ..models.mark import Mark
  from ..models.place import Place





T = TypeVar("T", bound="Picture")



@_attrs_define
class Picture:
    """ `[picture]` in `domain.toml`: how this domain's states and observations are drawn. Every
    part is optional; what it leaves out is not drawn.

        Attributes:
            areas (list[Area] | Unset): Lists of items in the state, each covering cells.
            belief (None | str | Unset): What the belief's picture locates, by its name (a code's or a mark's): each cell
                shows
                how much of the belief's weight puts it there.
            categories (list[Category] | Unset): Categorical fields, drawn as lines below the board.
            codes (list[Code] | Unset): The cell codes of the grid, the view, the places and coded categories.
            directions (list[list[int]] | Unset): The unit step `[dx, dy]` of each direction number a mark's `facing` field
                holds (0, 1,
                ...): the mark is drawn as an arrow that way.
            grid (None | str | Unset): The state's field holding the board's cells: a list of columns of cell codes,
                `grid[x][y]`, each code named in `codes`.
            height (int | None | str | Unset):
            marks (list[Mark] | Unset): Things at one position each, drawn over the board in this order (the last on top).
            note (None | str | Unset): A short text printed beside the board's last row (a legend, a reminder).
            places (list[Place] | Unset): Fixed cells whose content the state holds (or that always hold one code).
            view (None | str | Unset): The observation's field holding the agent's egocentric view: columns of cell codes,
                `view[i][j]`, i from left to right, j from the farthest row to the agent's own, the
                agent at the bottom centre looking up.
            width (int | None | str | Unset):
            y_axis (YAxis | Unset): Which way y grows on a board as drawn.
     """

    areas: list[Area] | Unset = UNSET
    belief: None | str | Unset = UNSET
    categories: list[Category] | Unset = UNSET
    codes: list[Code] | Unset = UNSET
    directions: list[list[int]] | Unset = UNSET
    grid: None | str | Unset = UNSET
    height: int | None | str | Unset = UNSET
    marks: list[Mark] | Unset = UNSET
    note: None | str | Unset = UNSET
    places: list[Place] | Unset = UNSET
    view: None | str | Unset = UNSET
    width: int | None | str | Unset = UNSET
    y_axis: YAxis | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.area import Area # noqa: PLC0415
        from ..models.category import Category # noqa: PLC0415
        from ..models.code import Code # noqa: PLC0415
        from ..models.mark import Mark # noqa: PLC0415
        from ..models.place import Place # noqa: PLC0415
        areas: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.areas, Unset):
            areas = []
            for areas_item_data in self.areas:
                areas_item = areas_item_data.to_dict()
                areas.append(areas_item)



        belief: None | str | Unset
        if isinstance(self.belief, Unset):
            belief = UNSET
        else:
            belief = self.belief

        categories: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.categories, Unset):
            categories = []
            for categories_item_data in self.categories:
                categories_item = categories_item_data.to_dict()
                categories.append(categories_item)



        codes: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.codes, Unset):
            codes = []
            for codes_item_data in self.codes:
                codes_item = codes_item_data.to_dict()
                codes.append(codes_item)



        directions: list[list[int]] | Unset = UNSET
        if not isinstance(self.directions, Unset):
            directions = []
            for directions_item_data in self.directions:
                directions_item = directions_item_data


                directions.append(directions_item)



        grid: None | str | Unset
        if isinstance(self.grid, Unset):
            grid = UNSET
        else:
            grid = self.grid

        height: int | None | str | Unset
        if isinstance(self.height, Unset):
            height = UNSET
        else:
            height = self.height

        marks: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.marks, Unset):
            marks = []
            for marks_item_data in self.marks:
                marks_item = marks_item_data.to_dict()
                marks.append(marks_item)



        note: None | str | Unset
        if isinstance(self.note, Unset):
            note = UNSET
        else:
            note = self.note

        places: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.places, Unset):
            places = []
            for places_item_data in self.places:
                places_item = places_item_data.to_dict()
                places.append(places_item)



        view: None | str | Unset
        if isinstance(self.view, Unset):
            view = UNSET
        else:
            view = self.view

        width: int | None | str | Unset
        if isinstance(self.width, Unset):
            width = UNSET
        else:
            width = self.width

        y_axis: str | Unset = UNSET
        if not isinstance(self.y_axis, Unset):
            y_axis = self.y_axis.value



        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if areas is not UNSET:
            field_dict["areas"] = areas
        if belief is not UNSET:
            field_dict["belief"] = belief
        if categories is not UNSET:
            field_dict["categories"] = categories
        if codes is not UNSET:
            field_dict["codes"] = codes
        if directions is not UNSET:
            field_dict["directions"] = directions
        if grid is not UNSET:
            field_dict["grid"] = grid
        if height is not UNSET:
            field_dict["height"] = height
        if marks is not UNSET:
            field_dict["marks"] = marks
        if note is not UNSET:
            field_dict["note"] = note
        if places is not UNSET:
            field_dict["places"] = places
        if view is not UNSET:
            field_dict["view"] = view
        if width is not UNSET:
            field_dict["width"] = width
        if y_axis is not UNSET:
            field_dict["y_axis"] = y_axis

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.area import Area # noqa: PLC0415
        from ..models.category import Category # noqa: PLC0415
        from ..models.code import Code # noqa: PLC0415
        from ..models.mark import Mark # noqa: PLC0415
        from ..models.place import Place # noqa: PLC0415
        d = dict(src_dict)
        _areas = d.pop("areas", UNSET)
        areas: list[Area] | Unset = UNSET
        if _areas is not UNSET:
            areas = []
            for areas_item_data in _areas:
                areas_item = Area.from_dict(areas_item_data)



                areas.append(areas_item)


        def _parse_belief(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        belief = _parse_belief(d.pop("belief", UNSET))


        _categories = d.pop("categories", UNSET)
        categories: list[Category] | Unset = UNSET
        if _categories is not UNSET:
            categories = []
            for categories_item_data in _categories:
                categories_item = Category.from_dict(categories_item_data)



                categories.append(categories_item)


        _codes = d.pop("codes", UNSET)
        codes: list[Code] | Unset = UNSET
        if _codes is not UNSET:
            codes = []
            for codes_item_data in _codes:
                codes_item = Code.from_dict(codes_item_data)



                codes.append(codes_item)


        _directions = d.pop("directions", UNSET)
        directions: list[list[int]] | Unset = UNSET
        if _directions is not UNSET:
            directions = []
            for directions_item_data in _directions:
                directions_item = cast(list[int], directions_item_data)

                directions.append(directions_item)


        def _parse_grid(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        grid = _parse_grid(d.pop("grid", UNSET))


        def _parse_height(data: object) -> int | None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | str | Unset, data)

        height = _parse_height(d.pop("height", UNSET))


        _marks = d.pop("marks", UNSET)
        marks: list[Mark] | Unset = UNSET
        if _marks is not UNSET:
            marks = []
            for marks_item_data in _marks:
                marks_item = Mark.from_dict(marks_item_data)



                marks.append(marks_item)


        def _parse_note(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        note = _parse_note(d.pop("note", UNSET))


        _places = d.pop("places", UNSET)
        places: list[Place] | Unset = UNSET
        if _places is not UNSET:
            places = []
            for places_item_data in _places:
                places_item = Place.from_dict(places_item_data)



                places.append(places_item)


        def _parse_view(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        view = _parse_view(d.pop("view", UNSET))


        def _parse_width(data: object) -> int | None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | str | Unset, data)

        width = _parse_width(d.pop("width", UNSET))


        _y_axis = d.pop("y_axis", UNSET)
        y_axis: YAxis | Unset
        if isinstance(_y_axis,  Unset):
            y_axis = UNSET
        else:
            y_axis = YAxis(_y_axis)




        picture = cls(
            areas=areas,
            belief=belief,
            categories=categories,
            codes=codes,
            directions=directions,
            grid=grid,
            height=height,
            marks=marks,
            note=note,
            places=places,
            view=view,
            width=width,
            y_axis=y_axis,
        )

        return picture

